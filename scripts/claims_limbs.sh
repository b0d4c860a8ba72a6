#!/usr/bin/env bash
# Reproduces the numbers of docs/claims.md for the paper's claims C2 (Fig. 4c) and C3 (Fig. 5c):
# fields of the lizard models, displacement against flatness, speed against weight share.
# Usage: scripts/claims_limbs.sh [OUT_DIR]   (default results/claims; about two minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
undulate=build/release/undulate
[ -x "$undulate" ] || { echo "claims_limbs: build the release preset first (scripts/setup)" >&2; exit 2; }
out=${1:-results/claims}
mkdir -p "$out"

# C2: height functions of the lizard with both limb pairs, fore only, hind only, and the limbless
# body with the same wave (xi = 0.65) for reference.
for model in lizard-kadwa lizard-fore-only lizard-hind-only; do
  "$undulate" -q field "$model" --grid 81 --out "$out/field-$model"
done
"$undulate" -q field serpenoid-granular --set body.spatial_frequency=0.65 --grid 81 \
  --out "$out/field-limbless"

# C2: forward displacement of clockwise ellipses (head-to-tail waves) against flatness sigma,
# each at its best orientation (12 angles), at a fixed amplitude a = 6 1/BL and at a fixed path
# length in shape space (that of the a = 6, sigma = 0.5 ellipse).
"$undulate" -q sweep lizard-kadwa --gait ellipse:a=6,direction=cw --vary sigma=0:1:11 \
  --vary angle=0:165:12 --out "$out/sigma-amplitude" >/dev/null
for sigma in 0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1; do
  a=$(/usr/bin/python3 -c "
import math
def perimeter(s):  # Ramanujan, semi-axes 1 and s
    h = ((1 - s) / (1 + s)) ** 2
    return math.pi * (1 + s) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h)))
print(6 * perimeter(0.5) / perimeter($sigma))")
  "$undulate" -q sweep lizard-kadwa --gait "ellipse:a=$a,sigma=$sigma,direction=cw" \
    --vary angle=0:165:12 --out "$out/sigma-path-$sigma" >/dev/null
done

# C3: speed against gamma for pace (xi = 1), lateral sequence (0.75) and trot (0.5) at three limb
# lengths, on the clockwise circle r = 5 1/BL (a travelling wave: there the girdle-phase rule
# gives exactly the footfalls of each gait).
"$undulate" -q sweep lizard-kadwa --gait circle:r=5,direction=cw --vary limbs.gamma=0:1:21 \
  --vary body.spatial_frequency=1,0.75,0.5 --vary limbs.length=0.05,0.17,0.30 --out "$out/gamma" \
  >/dev/null

/usr/bin/python3 scripts/claims_limbs.py "$out"
