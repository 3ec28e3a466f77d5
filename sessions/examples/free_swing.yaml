# A pendulum test in control free (issue 13): the device switched off (no
# actuator force), the leg released at rest at 60 deg of flexion with the
# limb load and the passive knee of Riener & Edrich 1999 with a damping of
# 2 N m s/rad.  It swings to about -2.5 deg and settles near 9 deg within
# 10 s.  In control free the samples' knee_cmd columns carry the forward
# reference (kx_fwd), so the tracking error is Bullet against it.  A free
# phase needs only its length (no speed: the command is not followed).
session: free swing
patient:
  height_m: 1.70
  mass_kg: 72
  limb_load: true
  passive: {model: riener1999, damping_Nm_s_rad: 2}
control: free
initial: {knee_deg: 60, knee_vel_deg_s: 0}
phases:
  - name: released
    duration_s: 10
