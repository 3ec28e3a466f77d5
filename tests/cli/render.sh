#!/bin/sh
# kneexo render / snapshot end to end: a run of short_demo rendered to MP4
# and read back with ffprobe (codec, pixel format, frame count, duration),
# stills of the requested size, the default output names, the safety demo's
# stopped run, refusals (exit 2) and unwritable outputs (exit 4).
. "$(dirname "$0")/lib.sh"
EX=sessions/examples
command -v ffprobe >/dev/null 2>&1 || { echo "FAIL: ffprobe missing (Debian package ffmpeg)"; exit 1; }

expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(runs_in "$TMP/runs" | head -1)"
[ -s "$RUN/samples.csv" ] && ok || bad "no run directory"

# probe FILE KEY: one stream field (nb_read_frames counts decoded frames)
probe() {
  ffprobe -v error -count_frames -select_streams v:0 -show_entries "stream=$2" \
    -of default=nw=1:nk=1 "$1" 2>/dev/null | head -1
}
fdur() { ffprobe -v error -show_entries format=duration -of default=nw=1:nk=1 "$1" 2>/dev/null; }

# 2 s at 30 fps: 60 frames, 2.000 s, H.264 yuv420p at the requested size.
V="$TMP/clip.mp4"
expect_rc 0 "$KX" render "$RUN" --from 2 --to 4 --fps 30 --size 320x240 --out "$V" --quiet
expect_out "$V"
[ "$(probe "$V" codec_name)" = h264 ] && ok || bad "codec is $(probe "$V" codec_name), want h264"
[ "$(probe "$V" pix_fmt)" = yuv420p ] && ok || bad "pix_fmt is $(probe "$V" pix_fmt)"
[ "$(probe "$V" nb_read_frames)" = 60 ] && ok || bad "frames: $(probe "$V" nb_read_frames), want 60"
[ "$(probe "$V" width)x$(probe "$V" height)" = 320x240 ] && ok || bad "size $(probe "$V" width)x$(probe "$V" height)"
[ "$(probe "$V" r_frame_rate)" = 30/1 ] && ok || bad "frame rate $(probe "$V" r_frame_rate)"
awk -v d="$(fdur "$V")" 'BEGIN { exit !(d > 1.999 && d < 2.001) }' && ok || bad "duration $(fdur "$V"), want 2.000"
ls -A "$TMP" | grep -q '\.part\|^\.clip' && bad "temporary video left behind" || ok

# Another rate and a fractional interval: ceil(1.25 s x 24) = 30 frames.
V2="$TMP/clip24.mp4"
expect_rc 0 "$KX" render "$RUN" --from 10 --to 11.25 --fps 24 --size 160x120 --camera front --no-leg --out "$V2" --quiet
[ "$(probe "$V2" nb_read_frames)" = 30 ] && ok || bad "24 fps frames: $(probe "$V2" nb_read_frames), want 30"
awk -v d="$(fdur "$V2")" 'BEGIN { exit !(d > 1.249 && d < 1.251) }' && ok || bad "24 fps duration $(fdur "$V2")"

# The default output: RUN_DIR/video.mp4.
expect_rc 0 "$KX" render "$RUN" --to 0.5 --size 160x120 --camera three-quarter --quiet
[ -s "$RUN/video.mp4" ] && ok || bad "no RUN_DIR/video.mp4"
[ "$(probe "$RUN/video.mp4" nb_read_frames)" = 15 ] && ok || bad "default render frames"

# Stills: the requested size, and the default name RUN_DIR/snapshot_T.png.
P="$TMP/still.png"
expect_rc 0 "$KX" snapshot "$RUN" --t 5 --size 320x240 --out "$P"
[ "$(head -c 8 "$P" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] && ok || bad "snapshot is not a PNG"
[ "$(probe "$P" width)x$(probe "$P" height)" = 320x240 ] && ok || bad "snapshot size $(probe "$P" width)x$(probe "$P" height)"
expect_rc 0 "$KX" snapshot "$RUN" --t 12.5 --size 200x100 --camera front
[ -s "$RUN/snapshot_12.5.png" ] && ok || bad "no RUN_DIR/snapshot_12.5.png"
[ "$(probe "$RUN/snapshot_12.5.png" width)" = 200 ] && ok || bad "default snapshot width"

# A stopped run renders too (the HUD shows HELD and the cause).
expect_rc 3 "$KX" run "$EX/safety_demo.yaml" --out "$TMP/sruns" --quiet
SRUN="$TMP/sruns/$(runs_in "$TMP/sruns" | head -1)"
expect_rc 0 "$KX" render "$SRUN" --from 3.5 --size 160x120 --out "$TMP/stop.mp4" --quiet
expect_rc 0 "$KX" snapshot "$SRUN" --t 4.5 --size 320x180 --out "$TMP/stop.png"

# Refusals: exit 2, and nothing written.
expect_rc 2 "$KX" render
expect_rc 2 "$KX" render "$TMP/nosuch"
expect_rc 2 "$KX" render "$RUN" --size 641x480;  expect_err "even"
expect_rc 2 "$KX" render "$RUN" --size 640;      expect_err "size"
expect_rc 2 "$KX" render "$RUN" --size 8x8
expect_rc 2 "$KX" render "$RUN" --fps 0;         expect_err "fps"
expect_rc 2 "$KX" render "$RUN" --fps 30.5
expect_rc 2 "$KX" render "$RUN" --camera top;    expect_err "camera"
expect_rc 2 "$KX" render "$RUN" --from 5 --to 3
expect_rc 2 "$KX" render "$RUN" --to 999;        expect_err "covers"
expect_rc 2 "$KX" render "$RUN" --from -1
expect_rc 2 "$KX" render "$RUN" --preset placebo
expect_rc 2 "$KX" render "$RUN" --bogus
expect_rc 2 "$KX" render "$RUN" "$RUN"
expect_rc 2 "$KX" snapshot "$RUN";               expect_err "\-\-t"
expect_rc 2 "$KX" snapshot "$RUN" --t 999
expect_rc 2 "$KX" snapshot "$RUN" --t abc
expect_rc 2 "$KX" snapshot "$TMP/nosuch" --t 1
expect_rc 2 "$KX" snapshot "$RUN" --t 1 --camera
[ -e "$RUN/snapshot_999.png" ] && bad "refused snapshot wrote a file" || ok

# Unwritable outputs: exit 4, no partial file.
expect_rc 4 "$KX" render "$RUN" --to 0.2 --size 160x120 --out /nonexistent/dir/v.mp4 --quiet
expect_err "/nonexistent/dir/v.mp4"
expect_rc 4 "$KX" snapshot "$RUN" --t 1 --size 160x120 --out /nonexistent/dir/s.png
expect_rc 4 "$KX" snapshot "$RUN" --t 1 --size 160x120 --out "$RUN/samples.csv/s.png"

done_tests
