#!/bin/sh
# The golden suite can fail, and fails where it should (the mutation check).
# The paper's case is run with three copies of assets/ ($KNEEXO_ASSETS):
#   unchanged          -> passes its golden (tests/golden/paper);
#   coupler mass +5 %  -> the forces fail (actuator_force_N, b_fx_N, b_fy_N
#                         and their ref_ columns), the positions and angles
#                         pass (i_x_mm, i_y_mm, knee_deg, s1_mm, ...): the
#                         linkage is position-driven, so mass moves no pose;
#   GF 0.5 mm longer   -> the strokes fail (s1_mm, s1_cmd_mm: another
#                         actuator length for the same knee angle), the knee
#                         angles and the tibia point I pass.
# The failing columns are read from compare's "MISMATCH NAME" lines.
. "$(dirname "$0")/lib.sh"
unset KNEEXO_ASSETS
G=tests/golden/paper
SCRIPT=sessions/examples/paper.yaml
[ -s "$G/samples.csv" ] && ok || bad "no golden $G"

# mass_of ELEMENT_ID [ASSETS]: the element's mass (kg) from kneexo model --json
mass_of() {
  KNEEXO_ASSETS=${2:-assets} "$KX" model --json |
    awk -v id="$1" '$1 == "\"id\":" { f = ($2 == id ",") }
                    f && $1 == "\"mass_kg\":" { sub(/,$/, "", $2); print $2; exit }'
}
gf_of() {
  KNEEXO_ASSETS=${1:-assets} "$KX" model --json |
    awk '$1 == "\"GF\":" { sub(/,$/, "", $2); print $2; exit }'
}
# variant NAME: run the paper case with $TMP/NAME as the assets, compare
variant() {
  KNEEXO_ASSETS="$TMP/$1" "$KX" run "$SCRIPT" --out "$TMP/runs-$1" --quiet >/dev/null \
    2>"$TMP/err" </dev/null && ok || bad "$1: run failed: $(head -c 300 "$TMP/err")"
  "$KX" compare "$TMP/runs-$1/$(runs_in "$TMP/runs-$1" | head -1)" "$G" \
    > "$TMP/$1.cmp" 2>&1
  echo $? > "$TMP/$1.rc"
  awk '/^MISMATCH /{print $2}' "$TMP/$1.cmp" > "$TMP/$1.fail"
}
fails()  { grep -qx "$2" "$TMP/$1.fail" && ok || bad "$1: $2 should fail and does not"; }
passes() { grep -qx "$2" "$TMP/$1.fail" && bad "$1: $2 should pass and fails: $(grep "^MISMATCH $2 " "$TMP/$1.cmp")" || ok; }

# The unchanged copy passes (so the copying itself moves nothing).
cp -r assets "$TMP/base"
variant base
[ "$(cat "$TMP/base.rc")" = 0 ] && ok || bad "unperturbed model fails its golden: $(grep MISMATCH "$TMP/base.cmp" | head -5)"
[ -s "$TMP/base.fail" ] && bad "unperturbed model has mismatches" || ok

# +5 % mass on the coupler (element 4): a mass_override_kg of 1.05 x its mesh mass.
m=$(mass_of 4)
m5=$(awk -v m="$m" 'BEGIN { printf "%.15g", 1.05 * m }')
awk -v m="$m" 'BEGIN { exit !(m > 0.05 && m < 1) }' && ok || bad "coupler mesh mass '$m' kg not plausible"
cp -r assets "$TMP/mass"
sed "/name: coupler,/ s/}[[:space:]]*\$/, mass_override_kg: $m5}/" assets/kneexo-model.yaml \
  > "$TMP/mass/kneexo-model.yaml"
mm=$(mass_of 4 "$TMP/mass")
awk -v a="$mm" -v b="$m" 'BEGIN { r = a / b; exit !(r > 1.0499999 && r < 1.0500001) }' && ok ||
  bad "perturbed coupler mass $mm kg is not 1.05 x $m"
[ "$(mass_of 3 "$TMP/mass")" = "$(mass_of 3)" ] && ok || bad "the mass edit moved another element"
variant mass
[ "$(cat "$TMP/mass.rc")" = 1 ] && ok || bad "coupler +5 %: compare exited $(cat "$TMP/mass.rc"), want 1"
for c in actuator_force_N b_fx_N b_fy_N ref_actuator_force_N ref_b_fx_N ref_b_fy_N; do fails mass "$c"; done
for c in i_x_mm i_y_mm knee_deg knee_cmd_deg s1_mm s1_cmd_mm ref_i_x_mm ref_i_y_mm loop_err_mm \
         phase state t_s events status safety_stop; do passes mass "$c"; done

# GF 0.5 mm longer.
gf=$(gf_of)
gf5=$(awk -v g="$gf" 'BEGIN { printf "%.6g", g + 0.5 }')
cp -r assets "$TMP/gf"
sed "s/^\\([[:space:]]*GF_mm:[[:space:]]*\\)[0-9.][0-9.]*/\\1$gf5/" assets/kneexo-model.yaml \
  > "$TMP/gf/kneexo-model.yaml"
[ "$(gf_of "$TMP/gf")" = "$gf5" ] && ok || bad "perturbed GF is $(gf_of "$TMP/gf"), want $gf5 (was $gf)"
variant gf
[ "$(cat "$TMP/gf.rc")" = 1 ] && ok || bad "GF +0.5 mm: compare exited $(cat "$TMP/gf.rc"), want 1"
for c in s1_mm s1_cmd_mm; do fails gf "$c"; done
for c in knee_deg knee_cmd_deg i_x_mm i_y_mm ref_i_x_mm ref_i_y_mm phase state t_s events status; do
  passes gf "$c"; done
echo "coupler +5 %: $(tr '\n' ' ' < "$TMP/mass.fail")"
echo "GF +0.5 mm:   $(tr '\n' ' ' < "$TMP/gf.fail")"
done_tests
