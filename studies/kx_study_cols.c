/*
** kx_study_cols — the summary columns of a study (see kx_study_cols.h).
*/
#include "kx_study_cols.h"

#include <string.h>

const kx_studydb_col kx_studydb_summary_cols[] = {
    { "t_start_s", 1, NULL }, { "t_end_s", 1, NULL }, { "simulated_s", 1, NULL },
    { "peak_force_N", 1, NULL }, { "rms_force_N", 1, NULL }, { "max_force_N", 1, NULL }, { "margin_N", 1, NULL },
    { "work_positive_J", 1, NULL }, { "work_negative_J", 1, NULL }, { "peak_power_W", 1, NULL },
    { "peak_b_force_N", 1, NULL }, { "max_knee_tracking_error_deg", 1, NULL },
    { "max_loop_violation_mm", 1, NULL },
    { "actuator_force_vs_ref_pct", 1, NULL }, { "b_fx_vs_ref_pct", 1, NULL }, { "b_fy_vs_ref_pct", 1, NULL },
    { "i_x_vs_ref_pct", 1, NULL }, { "i_y_vs_ref_pct", 1, NULL },
    { "validation_samples", 1, NULL }, { "steps", 1, NULL }, { "mlcp_fallbacks", 1, NULL },
    { "stop_cause", 0, NULL }, { "stop_t_s", 1, NULL },
    { "stroke_min_mm", 1, NULL }, { "stroke_max_mm", 1, NULL }, { "stroke_span_mm", 1, NULL },
    /* schema 3: the rest of run.json's summary (src: its path there) */
    { "peak_patient_torque_Nm", 1, "summary.total.peak_patient_torque_Nm" },
    { "patient_work_positive_J", 1, "summary.total.patient_work_positive_J" },
    { "patient_work_negative_J", 1, "summary.total.patient_work_negative_J" },
    { "fwd_max_knee_diff_deg", 1, "summary.total.bullet_vs_forward_reference.max_knee_diff_deg" },
    { "fwd_max_force_diff_N", 1, "summary.total.bullet_vs_forward_reference.max_force_diff_N" },
    { "fwd_force_min_N", 1, "summary.total.bullet_vs_forward_reference.force_min_N" },
    { "fwd_force_max_N", 1, "summary.total.bullet_vs_forward_reference.force_max_N" },
    { "fwd_steps", 1, "summary.total.bullet_vs_forward_reference.steps" },
    { "peak_ref_force_N", 1, "summary.total.peak_reference_force.force_N" },
    { "peak_ref_t_s", 1, "summary.total.peak_reference_force.t_s" },
    { "peak_ref_gravity_inertia_N", 1, "summary.total.peak_reference_force.gravity_inertia_N" },
    { "peak_ref_passive_N", 1, "summary.total.peak_reference_force.passive_N" },
    { "peak_ref_spastic_N", 1, "summary.total.peak_reference_force.spastic_N" },
    { "peak_ref_voluntary_N", 1, "summary.total.peak_reference_force.voluntary_N" },
    { "peak_ref_resistance_N", 1, "summary.total.peak_reference_force.resistance_N" },
    { "drive_name", 0, "summary.drive.name" },
    { "rotor_mass_at_slide_kg", 1, "summary.drive.rotor_mass_at_slide_kg" },
    { "drive_integrated_s", 1, "summary.drive.integrated_s" },
    { "electrical_energy_J", 1, "summary.drive.electrical_energy_J" },
    { "electrical_energy_Wh_per_h", 1, "summary.drive.electrical_energy_Wh_per_h" },
    { "regenerated_energy_J", 1, "summary.drive.regenerated_energy_J" },
    { "abs_electrical_energy_J", 1, "summary.drive.abs_electrical_energy_J" },
    { "copper_loss_J", 1, "summary.drive.copper_loss_J" },
    { "gear_screw_loss_J", 1, "summary.drive.gear_screw_loss_J" },
    { "friction_loss_J", 1, "summary.drive.friction_loss_J" },
    { "linkage_work_J", 1, "summary.drive.linkage_work_J" },
    { "rotor_kinetic_change_J", 1, "summary.drive.rotor_kinetic_change_J" },
    { "balance_residual_J", 1, "summary.drive.balance_residual_J" },
    { "balance_residual_pct", 1, "summary.drive.balance_residual_pct" },
    { "peak_current_A", 1, "summary.drive.peak_current_A" },
    { "rms_current_A", 1, "summary.drive.rms_current_A" },
    { "continuous_current_A", 1, "summary.drive.continuous_current_A" },
    { "peak_current_rating_A", 1, "summary.drive.peak_current_rating_A" },
    { "rms_over_continuous_ratio", 1, "summary.drive.rms_over_continuous" },
    { "peak_i2t_fraction", 1, "summary.drive.peak_i2t_fraction" },
    { "peak_thrust_N", 1, "summary.drive.peak_thrust_N" },
    { "rms_thrust_N", 1, "summary.drive.rms_thrust_N" },
    { "peak_slide_speed_mm_s", 1, "summary.drive.peak_slide_speed_mm_s" },
    { "peak_voltage_V", 1, "summary.drive.peak_voltage_V" },
    { "supply_V", 1, "summary.drive.supply_V" },
    { "peak_winding_temp_C", 1, "summary.drive.peak_winding_temp_C" },
    { "winding_max_C", 1, "summary.drive.winding_max_C" },
    { "winding_margin_K", 1, "summary.drive.winding_margin_K" },
    { "peak_housing_temp_C", 1, "summary.drive.peak_housing_temp_C" },
    { NULL, 0, NULL }
};
_Static_assert(sizeof kx_studydb_summary_cols / sizeof kx_studydb_summary_cols[0] <=
                   KX_STUDYDB_MAX_COLS, "KX_STUDYDB_MAX_COLS is too small");

int kx_study_output_known(const char *name)
{
    for (int i = 0; kx_studydb_summary_cols[i].name; i++)
        if (!strcmp(kx_studydb_summary_cols[i].name, name) && kx_studydb_summary_cols[i].numeric)
            return 1;
    return 0;
}
