#!/bin/sh
# Issue 10, items 1-2: no command writes over a run it did not create, and no
# temporary file is written through a symlink planted at a predictable name.
#  - compare --write-golden only into a new folder or an existing golden
#    (kx_compare.h, kx_golden_target_check): a run directory, a folder with
#    other files, or a file are refused with exit 2 and left byte for byte;
#  - snapshot/render never replace a run's run.json/samples.csv/events.csv;
#  - symlinks at the names the old code used (OUT.tmpPID, OUT.partPID,
#    GOLDEN/run.json.tmp ...) point at a victim file that stays untouched; a
#    golden's file that is a symlink is replaced, not written through.
. "$(dirname "$0")/lib.sh"
EX=sessions/examples

expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$TMP/runs" --quiet
RUN="$TMP/runs/$(runs_in "$TMP/runs" | head -1)"
[ -s "$RUN/samples.csv" ] && ok || bad "no run directory"
expect_rc 0 "$KX" run "$EX/short_demo.yaml" --out "$TMP/runs2" --quiet
RUN2="$TMP/runs2/$(runs_in "$TMP/runs2" | head -1)"
keep() { (cd "$1" && ls -A | sort && cat run.json samples.csv events.csv) | cksum; }
SUM=$(keep "$RUN"); SUM2=$(keep "$RUN2")

# 1. --write-golden into a run directory: itself, another run, refused.
expect_rc 2 "$KX" compare --write-golden "$RUN" "$RUN"
expect_err "is a run directory"
[ "$(keep "$RUN")" = "$SUM" ] && ok || bad "--write-golden RUN RUN changed the run"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$RUN2" --every 3
[ "$(keep "$RUN2")" = "$SUM2" ] && ok || bad "--write-golden into another run changed it"
# ... a run directory seen through another path (a symlink, ./ and ..)
ln -s "$RUN2" "$TMP/alias"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$TMP/alias/../$(basename "$TMP")/alias/."
[ "$(keep "$RUN2")" = "$SUM2" ] && ok || bad "--write-golden through a symlink changed the run"
# ... a folder with other files, and a plain file
mkdir "$TMP/notes"; echo "mine" >"$TMP/notes/todo.txt"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$TMP/notes"
expect_err "not a golden folder"
[ "$(ls -A "$TMP/notes")" = todo.txt ] && [ "$(cat "$TMP/notes/todo.txt")" = mine ] && ok || bad "notes folder changed"
echo x >"$TMP/plain"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$TMP/plain"
[ "$(cat "$TMP/plain")" = x ] && ok || bad "plain file changed"
# ... a folder with only a run.json that is not a golden's (a run's, cut down)
mkdir "$TMP/half"; cp "$RUN/run.json" "$TMP/half/"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$TMP/half"
cmp -s "$TMP/half/run.json" "$RUN/run.json" && ok || bad "half folder's run.json changed"

# 2. A new folder, an empty one, and an existing golden are written.
expect_rc 0 "$KX" compare --write-golden "$RUN" "$TMP/g" --every 5
grep -q '"golden"' "$TMP/g/run.json" && ok || bad "new golden has no golden record"
[ "$(ls -A "$TMP/g" | sort | tr '\n' ' ')" = "events.csv run.json samples.csv " ] && ok || bad "golden folder holds $(ls -A "$TMP/g")"
expect_rc 0 "$KX" compare --write-golden "$RUN2" "$TMP/g" --every 7
grep -q '"every":[[:space:]]*7' "$TMP/g/run.json" && ok || bad "existing golden not rewritten"
mkdir "$TMP/empty"
expect_rc 0 "$KX" compare --write-golden "$RUN" "$TMP/empty"
expect_rc 0 "$KX" compare "$RUN" "$TMP/empty"
# A golden's file that is a symlink to a victim: replaced, not written through.
echo "precious" >"$TMP/victim"
rm "$TMP/g/events.csv"; ln -s "$TMP/victim" "$TMP/g/events.csv"
expect_rc 0 "$KX" compare --write-golden "$RUN" "$TMP/g"
[ "$(cat "$TMP/victim")" = precious ] && ok || bad "golden write went through a symlink"
[ -f "$TMP/g/events.csv" ] && [ ! -L "$TMP/g/events.csv" ] && ok || bad "golden events.csv still a link"
# The old predictable temporary name planted in a golden: refused, victim kept.
ln -s "$TMP/victim" "$TMP/g/run.json.tmp"
expect_rc 2 "$KX" compare --write-golden "$RUN" "$TMP/g"
[ "$(cat "$TMP/victim")" = precious ] && ok || bad "run.json.tmp symlink written through"
rm "$TMP/g/run.json.tmp"

# 3. snapshot/render never over a run's records.
for f in run.json samples.csv events.csv; do
  expect_rc 2 "$KX" snapshot "$RUN" --t 1 --size 64x48 --out "$RUN/$f"
  expect_err "records"
done
[ "$(keep "$RUN")" = "$SUM" ] && ok || bad "snapshot changed the run's records"

# 4. Symlinks at the old temporaries' names (the pid is known: sh execs kneexo).
expect_rc 0 sh -c 'ln -s "$1" "$2.tmp$$" && exec "$3" snapshot "$4" --t 1 --size 64x48 --out "$2"' \
  sh "$TMP/victim" "$TMP/s.png" "$KX" "$RUN"
[ "$(cat "$TMP/victim")" = precious ] && ok || bad "snapshot wrote through OUT.tmpPID"
[ "$(head -c 4 "$TMP/s.png" | od -An -c | tr -d ' ')" = 211PNG ] && ok || bad "snapshot is not a PNG"
expect_rc 0 sh -c 'ln -s "$1" "$2.part$$" && exec "$3" render "$4" --to 0.3 --size 64x48 --out "$2" --quiet' \
  sh "$TMP/victim" "$TMP/v.mp4" "$KX" "$RUN"
[ "$(cat "$TMP/victim")" = precious ] && ok || bad "render wrote through OUT.partPID"
[ -s "$TMP/v.mp4" ] && ok || bad "no video"
# An output that is itself a symlink: replaced by the new file.
ln -s "$TMP/victim" "$TMP/l.png"
expect_rc 0 "$KX" snapshot "$RUN" --t 1 --size 64x48 --out "$TMP/l.png"
[ "$(cat "$TMP/victim")" = precious ] && [ ! -L "$TMP/l.png" ] && ok || bad "snapshot wrote through its output link"
# No temporaries left anywhere (but the planted links).
find "$TMP" -type l \( -name 's.png.tmp*' -o -name 'v.mp4.part*' \) -exec rm {} +
[ -z "$(find "$TMP" \( -name '.*.??????' -o -name '*.part*' -o -name '*.tmp*' \) -print)" ] && ok || bad "temporaries left: $(find "$TMP" -name '.*.??????')"
done_tests
