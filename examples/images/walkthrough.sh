#!/usr/bin/env bash
# From a synthetic RICM stack to the film's E and κ with their intervals:
# images synth -> images measure -> fit indentation (README "Contact images").
# Usage: examples/images/walkthrough.sh [OUTDIR]   (from the repository root; needs
# the release binary: cargo build --release -p poroslide-cli)
set -euo pipefail
out=${1:-images-walkthrough}
poroslide=${POROSLIDE:-target/release/poroslide}
mkdir -p "$out"

# 1. a 60 s indentation at 200 mN on the paper's PDMA film, seen by a 600 x 600 px
#    camera of 0.95 µm pixels every second (a0 = 138 µm, tau = 19 s are the truth)
"$poroslide" images synth --load 200mN --duration 60s --frames 60 \
    --pixel-size 0.95um --frame-size 600 --seed 7 \
    --out "$out/stack.tif" --truth "$out/truth.csv"

# 2. the contact per frame (the first frame at t = 1 s), with overlays of the first
#    and last frames and a plot of a(t)
"$poroslide" images measure "$out/stack.tif" --pixel-size 0.95um \
    --frame-interval 1s --start-time 1s --sliding-direction 0 \
    --out "$out/measured.csv" --contour "$out/contour.csv" \
    --overlay "$out/overlays" --plot "$out/radii.png"

# 3. the indentation fit reads t_s and a_m (weighted by a_stderr_m) as they are
"$poroslide" fit indentation "$out/measured.csv" --load 200mN --radius 25.9mm --thickness 1.5um
