#!/bin/sh
# Regenerates steady_paper_20000.npz: the paper preset (N = 37, N_t = 600, κ = 1, seed 0) after
# 20 000 τ̃ (200 M steps, about 20 minutes on one core), on the ⟨s⟩ plateau. The checkpoint
# holds the full state (positions, list references, generator), so tests resume from it.
set -e
cd "$(dirname "$0")"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
filament-lab sim --preset paper --duration 20000 --set record_every=10 --out "$tmp/bag" \
    --checkpoint "$tmp/steady.npz" --checkpoint-every 1000000000 --quiet
mv "$tmp/steady.npz" steady_paper_20000.npz
