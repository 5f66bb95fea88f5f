#!/bin/bash
# Coupled MPS-PD validation (docs/validation.md, section "Coupling"): runs the coupled
# cases at resolutions this machine runs in minutes and writes plots (docs/img/) and the
# table of docs/validation.md's Coupling section.
#   validation/run_coupling.sh [BUILD_DIR] [OUT_DIR] [CASE ...]
# CASE: hp_ptop hp_kfbi hp_kfbi125 hp_kfbi15 (dp 0.01 m), hp_dry10 hp_dry125 hp_dry15 (the PD
# plate alone), hp20_ptop hp20_kfbi hp20_kfbi15 hp_dry20 hp_dry20_15 (dp 0.02 m), gate,
# gate_ptop gate_kfbi1 gate_kfbi1_r15 gate_kfbi1_r3 gate_kfbi15 (the gate study: PtoP, KFBI dp/dx
# 1 and 1.5, r_ei; PD undamped), gate_ptop_dt2 gate_kfbi1_dt2 (half the fluid step), gate_ptop_kv
# gate_kfbi1_kv gate_kfbi1_r15_kv gate_kfbi1_r3_kv gate_ptop_dt2_kv gate_dry25_swing_kv (with the case's Kelvin-Voigt damping; gate_ptop_kv_fd: wall divergence over fluid pairs), gate_dry25
# gate_dry25_plain gate_dry25_swing gate_dry15 gate_dry15_plain gate_dry125 (the gate's PD
# cantilever alone, dx 2.5, 1.667, 1.25 mm),
# baffle_fracture, baffle_fracture_sm (step-mean velocity), baffle_fracture_dp4 (fluid dp 4 mm; _pd5: PD step 5e-6 s; _sm: step-mean velocity; _pd5_sm: both; _pd5_sm_v3: and contact stiffness for 3 m/s; _pd5_sm_kv: the case's Kelvin-Voigt damping, which the others turn off; _fd: the case as committed, to 0.5 s), elastic_baffle,
# elastic_baffle_dp5 elastic_baffle_dp4 (fluid dp 5 and 4 mm; dp5_plain: plain LPS; _kv: Kelvin-Voigt; _fd: wall divergence over fluid pairs; elastic_baffle_fd: elastic_baffle so), elastic_baffle_interp (the PD velocity on the structural particles), elastic_baffle_plain
# elastic_baffle_plain_interp (plain LPS), elastic_baffle_g0025 elastic_baffle_plain_g0025 (gamma 0.0025),
# baffle_dry4 baffle_dry4_plain baffle_dry2 baffle_dry2_plain (the
# baffle's PD cantilever alone), hanging_plate, pc020_on ... pc060_on,
# pc020_off ... pc060_off (pre-cracked plate, L_PC = 0.02-0.06 m in mm, DEM contact on/off;
# pc040_off_p etc.: perturbed PD lattice)
# (default: all but hp_kfbi and hp_kfbi15, the two longest, the gate study's gate_* runs
# (40 min each on a loaded machine), baffle_fracture_dp4* (half an hour each), and the pre-cracked
# plate's L_PC 0.03, 0.05 and contact-off 0.02, 0.06).
# A run that already completed in OUT_DIR is reused (FORCE=1 reruns it). Extra
# `mpspd run` options for every case: MPSPD_ARGS. HP_END sets the hydrostatic runs' end
# time (default 0.15 s; the paper runs 4 s), GATE_END the gate runs' (default 0.2 s; the
# experiment: 0.4 s).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}
OUT=${2:-$ROOT/runs/validation_coupling}
shift $(( $# > 2 ? 2 : $# ))
CASES=${*:-hp_dry10 hp_dry125 hp_dry15 hp_dry20 hp_dry20_15 hp20_ptop hp20_kfbi hp20_kfbi15 hp_ptop hp_kfbi125 gate baffle_fracture elastic_baffle elastic_baffle_plain baffle_dry4 baffle_dry4_plain baffle_dry2 baffle_dry2_plain pc020_on pc040_on pc060_on pc040_off}
source "$ROOT/validation/common.sh"
HP_END=${HP_END:-0.15}

eb_case() {  # name fluid-spacing [options]: the elastic baffle with the PD baffle at dx 4 mm
  # (three particles through, lattice centred), Table 9's fluid step, to 0.45 s, frames every 0.01 s
  local name=$1 dp=$2
  shift 2
  run "$name" elastic_baffle --set fluid.spacing="$dp" --set structures.0.spacing=4.0e-3 \
    --set "structures.0.origin=[0.002,0.002,0]" --set time.dt="${EB_DT:-2.5e-4}" --set structures.0.time_step=2.5e-5 \
    --set time.end="${EB_END:-0.45}" --set output.interval=0.01 "$@"
}
gate_case() {  # name PD-spacing [options]: the gate at dp = 2.5 mm in a 0.02 m slice (y 0-0.02 m)
  local name=$1 dx=$2
  shift 2
  run "$name" elastic_gate --set fluid.spacing=0.0025 --set structures.0.spacing="$dx" \
    --set "fluid.walls.0.tank.max=[0.5,0.02,0.2]" --set "fluid.regions.0.box.max=[0.5,0.02,0.14]" \
    --set "fluid.walls.1.box.max=[0.4,0.02,0.2]" --set "structures.0.shape.box.max=[0.4,0.02,0.084]" \
    --set "probes.0.at=[0.3975,0.01,0.0]" --set "probes.1.at=[0.3975,0.01,0.0]" \
    --set time.end="${GATE_END:-0.2}" --set output.interval=0.05 --set structures.0.time_step=5.0e-6 "$@"
}
bf4_case() {  # name PD-step checkpoint-interval [options]: the baffle fracture at fluid dp 4 mm
  # (PD dx 1.5 mm, lattice offset), Table 9's fluid step 2.5e-4 s, to 0.4 s, frames every 0.01 s
  local name=$1 h=$2 ck=$3
  shift 3
  run "$name" elastic_baffle_fracture --set fluid.spacing=0.004 \
    --set structures.0.spacing=1.5e-3 --set "structures.0.origin=[0.001,-0.0005,0]" \
    --set time.dt=2.5e-4 --set structures.0.time_step="$h" --set time.end="${BAFFLE_END:-0.4}" \
    --set output.interval=0.01 --set output.checkpoint_interval="$ck" "$@"
}
# The gate study of 2026-12-18 ran the PD gate undamped, and the baffle-fracture runs up to
# 2026-12-22 the baffle; both cases now have the rubber's Kelvin-Voigt damping (kelvin_voigt_time
# 1e-5 s, docs/coupling.md, "Fast PD modes and the staggered exchange"): those runs keep it off to
# stay what they were, the *_kv cases below have it.
UNDAMPED="--set structures.0.kelvin_voigt_time=0"
# The baffle-fracture case's collision distance is 0.8 dp since 2026-12-22 (docs/mps.md, "Collision
# distance and thin sheets"): the runs before it keep the solver's 0.5 dp to stay what they were.
NARROW_COLLISION="--set fluid.collision.distance=0.5"
# A wall particle's div u* over its fluid pairs only since 2026-12-22 (ppe.wall_divergence: fluid,
# docs/mps.md "Walls"); the runs recorded before it that were compared with it keep every pair.
ALL_PAIRS_WALL_DIVERGENCE="--set fluid.ppe.wall_divergence=all"

for c in $CASES; do
  case $c in
    # hydrostatic plate (Table 7): dp = 0.01 m, PD dx = 0.01 (PtoP and KFBI), 8e-3, 6.667e-3
    hp_ptop) run hp_ptop hydrostatic_plate --set coupling.method=ptop --set time.end="$HP_END" ;;
    hp_kfbi) run hp_kfbi hydrostatic_plate --set time.end="$HP_END" ;;
    hp_kfbi125) run hp_kfbi125 hydrostatic_plate --set structures.0.spacing=8.0e-3 --set time.end="$HP_END" ;;
    hp_kfbi15) run hp_kfbi15 hydrostatic_plate --set structures.0.spacing=6.6667e-3 \
                 --set structures.0.time_step=1.0e-6 --set time.end="$HP_END" ;;
    # the PD plate alone under the exact hydrostatic load (structure error, no fluid)
    hp_dry10) run hp_dry10 hydrostatic_plate_dry ;;
    hp_dry125) run hp_dry125 hydrostatic_plate_dry --set structures.0.spacing=8.0e-3 --set structures.0.time_step=1.0e-6 ;;
    hp_dry15) run hp_dry15 hydrostatic_plate_dry --set structures.0.spacing=6.6667e-3 --set structures.0.time_step=1.0e-6 ;;
    hp_dry20) run hp_dry20 hydrostatic_plate_dry --set structures.0.spacing=0.02 \
                --set "structures.0.loads.0.region.box.min=[0,-0.1,-0.011]" ;;
    hp_dry20_15) run hp_dry20_15 hydrostatic_plate_dry --set structures.0.spacing=0.013333 \
                --set "structures.0.loads.0.region.box.min=[0,-0.1,-0.011]" ;;
    # coarse fluid (dp = 0.02 m, two particles across the channel): the coupling check in
    # a minute (dp/dx = 1.25 would put 2.5 PD spacings through the plate: 1.5 instead)
    hp20_ptop) run hp20_ptop hydrostatic_plate --set fluid.spacing=0.02 --set structures.0.spacing=0.02 \
                --set coupling.method=ptop --set time.end=0.2 ;;
    hp20_kfbi) run hp20_kfbi hydrostatic_plate --set fluid.spacing=0.02 --set structures.0.spacing=0.02 \
                --set time.end=0.2 ;;
    hp20_kfbi15) run hp20_kfbi15 hydrostatic_plate --set fluid.spacing=0.02 --set structures.0.spacing=0.013333 \
                --set time.end=0.2 ;;
    # elastic gate (Table 6) coarsened: dp = 2.5 mm (two MPS particles through the 5 mm gate;
    # at 5 mm it is one, and a one-particle sheet has no wetted normal), PD dx = 1.25 mm (four),
    # and a 0.02 m wide slice of the 0.1 m tank (the flow and the gate are two-dimensional)
    gate) gate_case gate 1.25e-3 --set structures.0.surface_correction=true $UNDAMPED ;;  # as run on 14 Dec (the case then had the correction)
    # the gate study (docs/validation.md, "Elastic gate"): dp/dx = 1 (PD dx = dp = 2.5 mm, two
    # PD particles through the gate) with PtoP and with KFBI at r_ei = 1.5, 2 and 3 dp; KFBI at
    # dp/dx = 2 is `gate` above. Table 6's PD step 5e-6 s in all (stable: 2.0e-5 s at 2.5 mm).
    # Plain LPS at two particles through: the surface correction leaves a section that thin
    # 2.8 times too soft in bending (gate_dry25: tip +177 % against beam theory; plain +10 %)
    gate_ptop) gate_case gate_ptop 2.5e-3 --set coupling.method=ptop --set structures.0.surface_correction=false $UNDAMPED ;;
    gate_kfbi1) gate_case gate_kfbi1 2.5e-3 --set structures.0.surface_correction=false $UNDAMPED ;;
    gate_kfbi1_r15) gate_case gate_kfbi1_r15 2.5e-3 --set coupling.radius=1.5 --set structures.0.surface_correction=false $UNDAMPED ;;
    gate_kfbi1_r3) gate_case gate_kfbi1_r3 2.5e-3 --set coupling.radius=3 --set structures.0.surface_correction=false $UNDAMPED ;;
    # diagnosis of the particle-scale noise the coupled gate grows from 0.1 s (docs/validation.md):
    # gate_ptop and gate_kfbi1 with half the fluid step, to 0.1 s, frames every 0.025 s
    gate_ptop_dt2) gate_case gate_ptop_dt2 2.5e-3 --set coupling.method=ptop --set structures.0.surface_correction=false $UNDAMPED \
                     --set time.dt=1.25e-4 --set time.end="${GATE_END:-0.1}" --set output.interval=0.025 ;;
    gate_kfbi1_dt2) gate_case gate_kfbi1_dt2 2.5e-3 --set structures.0.surface_correction=false $UNDAMPED \
                     --set time.dt=1.25e-4 --set time.end="${GATE_END:-0.1}" --set output.interval=0.025 ;;
    # rubber's internal damping: Kelvin-Voigt bond dashpots, retardation time KV (default 1e-5 s:
    # damping ratio tau w / 2, 0.03 at 1 kHz, 1e-4 at the gate's swing; docs/validation.md)
    gate_ptop_kv) gate_case gate_ptop_kv 2.5e-3 --set coupling.method=ptop --set structures.0.surface_correction=false \
                    --set structures.0.kelvin_voigt_time="${KV:-1e-5}" $ALL_PAIRS_WALL_DIVERGENCE ;;
    # the same with a wall particle's divergence over its fluid pairs (the solver since 2026-12-22)
    gate_ptop_kv_fd) gate_case gate_ptop_kv_fd 2.5e-3 --set coupling.method=ptop --set structures.0.surface_correction=false \
                    --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    gate_kfbi1_kv) gate_case gate_kfbi1_kv 2.5e-3 --set structures.0.surface_correction=false \
                     --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    gate_kfbi1_r15_kv) gate_case gate_kfbi1_r15_kv 2.5e-3 --set coupling.radius=1.5 --set structures.0.surface_correction=false \
                     --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    gate_kfbi1_r3_kv) gate_case gate_kfbi1_r3_kv 2.5e-3 --set coupling.radius=3 --set structures.0.surface_correction=false \
                     --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    gate_ptop_dt2_kv) gate_case gate_ptop_dt2_kv 2.5e-3 --set coupling.method=ptop --set structures.0.surface_correction=false \
                     --set time.dt=1.25e-4 --set time.end="${GATE_END:-0.1}" --set output.interval=0.025 \
                     --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    gate_dry25_swing_kv) run gate_dry25_swing_kv elastic_gate_dry --set structures.0.spacing=2.5e-3 \
                        --set structures.0.surface_correction=false --set "structures.0.loads.0.traction=[-1000,0,0]" \
                        --set structures.0.damping.ratio=1e-9 --set time.end=0.2 --set output.interval=0.025 \
                        --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    # KFBI at dp/dx = 1.5 (PD dx = 1.6667 mm, three particles through), plain LPS too (PD alone:
    # plain -4.5 %, corrected +28 % against beam theory at three particles)
    gate_kfbi15) gate_case gate_kfbi15 1.6667e-3 --set structures.0.surface_correction=false $UNDAMPED ;;
    # the gate's PD cantilever alone under 100 Pa (no fluid), at the study's PD spacings
    # (the surface-corrected two-particle section is 2.8 times softer, so slower: to 0.4 s)
    gate_dry25) run gate_dry25 elastic_gate_dry --set structures.0.spacing=2.5e-3 --set time.end=0.4 ;;
    gate_dry25_plain) run gate_dry25_plain elastic_gate_dry --set structures.0.spacing=2.5e-3 \
                        --set structures.0.surface_correction=false ;;
    # the same (plain LPS, dx 2.5 mm) swinging undamped under a sudden 1000 Pa, frames every
    # 0.025 s: the velocity noise of the PD gate alone at the coupled runs' amplitudes
    gate_dry25_swing) run gate_dry25_swing elastic_gate_dry --set structures.0.spacing=2.5e-3 \
                        --set structures.0.surface_correction=false --set "structures.0.loads.0.traction=[-1000,0,0]" \
                        --set structures.0.damping.ratio=1e-9 --set time.end=0.2 --set output.interval=0.025 ;;
    gate_dry15) run gate_dry15 elastic_gate_dry --set structures.0.spacing=1.6667e-3 ;;
    gate_dry15_plain) run gate_dry15_plain elastic_gate_dry --set structures.0.spacing=1.6667e-3 \
                        --set structures.0.surface_correction=false ;;
    gate_dry125) run gate_dry125 elastic_gate_dry --set structures.0.spacing=1.25e-3 ;;
    # baffle with fracture (Table 9, s0 = 0.127 as printed): fluid coarsened to dp = 6 mm (the
    # paper: 2 mm; two MPS layers in the 12 mm baffle), fluid step 5e-4 s (Courant ~0.2), PD at
    # the paper's dx = 1.5 mm (8 particles through the thickness, lattice shifted to fill it),
    # 20 PD sub-steps of 2.5e-5 s; frames every 0.01 s for the bond-stretch history; to 0.36 s
    # (the paper's contact with the floor: 0.301 s). 13 176 PD, 66 000 MPS particles.
    baffle_fracture) run baffle_fracture elastic_baffle_fracture --set fluid.spacing=0.006 \
            --set structures.0.spacing=1.5e-3 --set "structures.0.origin=[0.001,-0.0005,0]" \
            --set time.dt=5e-4 --set structures.0.time_step=2.5e-5 --set time.end="${BAFFLE_END:-0.36}" \
            --set output.interval=0.01 $UNDAMPED $NARROW_COLLISION ;;
    # the same with the structural particles' step-mean velocity (coupling.velocity, as the
    # elastic baffle's case sets it)
    baffle_fracture_sm) run baffle_fracture_sm elastic_baffle_fracture --set fluid.spacing=0.006 \
            --set structures.0.spacing=1.5e-3 --set "structures.0.origin=[0.001,-0.0005,0]" \
            --set time.dt=5e-4 --set structures.0.time_step=2.5e-5 --set time.end="${BAFFLE_END:-0.36}" \
            --set output.interval=0.01 --set coupling.velocity=step_mean $UNDAMPED $NARROW_COLLISION ;;
    # the same at fluid dp = 4 mm (15 particles across the tank; four MPS layers in the baffle at
    # x = 0.286-0.298 m, the outer two on its faces: at 6 mm the upstream layer is 5 mm behind its
    # face; 40 515 fluid, 119 796 wall particles) with Table 9's fluid step 2.5e-4 s (at dp 6 mm
    # 5e-4 s blew up in the splash after 0.32 s), 10 PD sub-steps, to 0.4 s, checkpoints every 0.02 s
    baffle_fracture_dp4) bf4_case baffle_fracture_dp4 2.5e-5 0.02 $UNDAMPED $NARROW_COLLISION ;;
    # the same with the step-mean velocity (at the PD velocity the baffle's MPS particles' pressure
    # blows up at 0.30 s and the run stops at 0.31 s)
    baffle_fracture_dp4_sm) bf4_case baffle_fracture_dp4_sm 2.5e-5 0.02 --set coupling.velocity=step_mean $UNDAMPED $NARROW_COLLISION ;;
    # the same with Table 9's PD step 5e-6 s (50 sub-steps; at 2.5e-5 s the run warns that a
    # contact is resolved with about 10 steps), checkpoints every 0.01 s
    baffle_fracture_dp4_pd5) bf4_case baffle_fracture_dp4_pd5 5e-6 0.01 $UNDAMPED $NARROW_COLLISION ;;
    # Table 9's PD step with the step-mean velocity (at 2.5e-5 s a fragment particle of the
    # broken end left through the floor at the contact, 0.3325 s)
    baffle_fracture_dp4_pd5_sm) bf4_case baffle_fracture_dp4_pd5_sm 5e-6 0.01 --set coupling.velocity=step_mean $UNDAMPED $NARROW_COLLISION ;;
    # the same with a contact stiffness for 3 m/s impacts instead of 1 m/s (the fragments reach the
    # floor at 2-5 m/s; at 1 m/s thrown particles sank up to 3 mm into it): fails earlier, 0.2635 s
    baffle_fracture_dp4_pd5_sm_v3) bf4_case baffle_fracture_dp4_pd5_sm_v3 5e-6 0.01 --set coupling.velocity=step_mean \
            --set coupling.contact.impact_speed=3 $UNDAMPED $NARROW_COLLISION ;;
    # Table 9's PD step, step-mean velocity and the case's Kelvin-Voigt damping (the runs above
    # predate it and keep it off): the baffle lands whole instead of shattering from 0.28 s
    baffle_fracture_dp4_pd5_sm_kv) bf4_case baffle_fracture_dp4_pd5_sm_kv 5e-6 0.01 --set coupling.velocity=step_mean $NARROW_COLLISION ;;
    # the same with the collision distance 0.8 dp for all pairs (the fluid's far-wall blow-up after
    # 0.39 s of the run above is the surge packing at 0.5 dp)
    baffle_fracture_dp4_pd5_sm_kv_c08) bf4_case baffle_fracture_dp4_pd5_sm_kv_c08 5e-6 0.01 --set coupling.velocity=step_mean \
            --set fluid.collision.wall_distance=0.8 ;;
    # 0.8 dp for fluid-fluid pairs, 0.5 dp for fluid-wall pairs (the baffle), every pair in a wall
    # particle's divergence (the solver before 2026-12-22 12:00 UTC)
    baffle_fracture_dp4_pd5_sm_kv_c08w05) bf4_case baffle_fracture_dp4_pd5_sm_kv_c08w05 5e-6 0.01 --set coupling.velocity=step_mean \
            $ALL_PAIRS_WALL_DIVERGENCE ;;
    # the case as committed: a wall particle's divergence over its fluid pairs (ppe.wall_divergence:
    # fluid, docs/mps.md "Walls"), to 0.5 s (the run above shattered and stopped at 0.41 s)
    baffle_fracture_dp4_fd) BAFFLE_END=${BAFFLE_END:-0.5} bf4_case baffle_fracture_dp4_fd 5e-6 0.01 \
            --set coupling.velocity=step_mean ;;
    # elastic baffle (s0 = 1) at the default case's resolution (dp 7.5 mm, dx 4 mm, 3 PD
    # particles through the thickness, lattice centred in it), Table 9's fluid step 2.5e-4 s
    # (at 5e-4 s the fluid blew up after 0.36 s: docs/validation.md), to 0.45 s: the
    # reference curves' rise, peak (0.22-0.26 s) and first fall
    elastic_baffle) eb_case elastic_baffle 7.5e-3 ;;
    # the same with the solver since 2026-12-22 (a wall particle's divergence over its fluid pairs)
    elastic_baffle_fd) eb_case elastic_baffle_fd 7.5e-3 ;;
    # the case at dp 5 mm (2.4 fluid spacings through the baffle, 20 184 fluid particles) and 4 mm
    # (3 spacings, 40 515 fluid particles), dx 4 mm:
    # the fluid's resolution at the same structure
    elastic_baffle_dp5) eb_case elastic_baffle_dp5 5e-3 ;;
    elastic_baffle_dp5_plain) eb_case elastic_baffle_dp5_plain 5e-3 --set structures.0.surface_correction=false ;;
    # and with rubber's Kelvin-Voigt damping (as the elastic gate; retardation time KV, default 1e-5 s)
    elastic_baffle_dp5_plain_kv) eb_case elastic_baffle_dp5_plain_kv 5e-3 --set structures.0.surface_correction=false \
            --set structures.0.kelvin_voigt_time="${KV:-1e-5}" $ALL_PAIRS_WALL_DIVERGENCE ;;
    # the same with a wall particle's divergence over its fluid pairs (the solver since 2026-12-22)
    elastic_baffle_dp5_plain_kv_fd) eb_case elastic_baffle_dp5_plain_kv_fd 5e-3 --set structures.0.surface_correction=false \
            --set structures.0.kelvin_voigt_time="${KV:-1e-5}" ;;
    elastic_baffle_dp4) eb_case elastic_baffle_dp4 4e-3 ;;
    # the same with the PD velocity of the last sub-step on the structural particles (eq 25, the
    # default of coupling.velocity; the case sets step_mean): the baffle is held bent at 66 mm
    elastic_baffle_interp) eb_case elastic_baffle_interp 7.5e-3 --set coupling.velocity=interpolated ;;
    # plain LPS (no surface correction): the PD baffle alone at dx 4 mm is +35 % too soft in
    # bending with the correction, +8 % without (baffle_dry4*, below); with either velocity
    elastic_baffle_plain) eb_case elastic_baffle_plain 7.5e-3 --set structures.0.surface_correction=false ;;
    elastic_baffle_plain_interp) eb_case elastic_baffle_plain_interp 7.5e-3 --set structures.0.surface_correction=false \
            --set coupling.velocity=interpolated ;;
    # gamma = 0.0025 (interpolated velocity): the mixed source's number-density term gamma rho / dt^2
    # as gamma = 0.01 has at the fluid step 5e-4 s (docs/validation.md, "Elastic baffle")
    elastic_baffle_g0025) eb_case elastic_baffle_g0025 7.5e-3 --set fluid.ppe.gamma=0.0025 \
            --set coupling.velocity=interpolated ;;
    elastic_baffle_plain_g0025) eb_case elastic_baffle_plain_g0025 7.5e-3 --set fluid.ppe.gamma=0.0025 \
            --set structures.0.surface_correction=false --set coupling.velocity=interpolated ;;
    # the baffle's PD cantilever alone under 100 Pa (no fluid): dx 4 mm (as the coupled runs) and
    # 2 mm (six particles through), with and without the surface correction
    baffle_dry4) run baffle_dry4 elastic_baffle_dry ;;
    baffle_dry4_plain) run baffle_dry4_plain elastic_baffle_dry --set structures.0.surface_correction=false ;;
    baffle_dry2) run baffle_dry2 elastic_baffle_dry --set structures.0.spacing=2e-3 --set "structures.0.origin=[0,0,0]" ;;
    baffle_dry2_plain) run baffle_dry2_plain elastic_baffle_dry --set structures.0.spacing=2e-3 --set "structures.0.origin=[0,0,0]" \
            --set structures.0.surface_correction=false ;;
    # hanging plate (Table 8; Yilmaz et al.) coarsened: dp = dx = 3.5 mm (the paper: 1.75 and
    # 1.167 mm), two PD particles and two MPS layers through the 7 mm plate (at dp 5 mm the fluid
    # lattice puts one layer in it: no wetted normal), Table 8's steps (2.5e-4 and 5e-6 s), to
    # 1.0 s (the water front reaches the plate, x = 0.8 m, at about 0.40 s); no public data: the paper's Fig. 32
    # shows two peaks of the displacement
    hanging_plate) run hanging_plate hanging_plate --set fluid.spacing=3.5e-3 --set structures.0.spacing=3.5e-3 \
            --set time.end="${HANG_END:-1.0}" --set output.interval=0.05 ;;
    # pre-cracked hanging plate (Table 10) coarsened: dp = 2.5 mm, PD dx = 0.079 / 32 =
    # 2.469 mm (the paper: 1.25 and 1 mm; two particles through the 5 mm plate, two MPS layers:
    # a one-layer sheet gets no wetted normal). dx divides the free height 0.079 m so that the
    # particles next to the rigid wall's face z = 0.079 m sit half a spacing below it, outside
    # its contact radius (at dx = 2.5 mm they sat 0.25 mm below it, 1 mm inside the contact
    # zone, and the contact tore the plate off at the clamp at t = 0); the lattice is shifted
    # by dx/4 in y so that the 40 columns keep 0.75 dx from the side walls. Fluid step 2.5e-4 s
    # (at 5e-4 s, the paper's Courant number, the fluid blew up when it hit the plate at 0.11 s:
    # 300 m/s, 1 MPa), PD step 1e-5 s (stable 2.2e-5), s0 from G0 at the horizon 7.44 mm (the
    # case's fracture_energy criterion: 0.00637; Table 10's 0.01 belongs to dx = 1 mm), to 0.2 s
    # (the paper's Figs. 42-43), and the tank's left end moved from x = 0 to 0.25 m (the water
    # reaches x < 0.3 m only after the plate broke; 92 000 wall particles instead of 154 000).
    # L_PC from the name (mm), contact on/off. A trailing _p (pc040_off_p): the PD lattice
    # perturbed by +-0.2 dx (seed 1; docs/pd.md "Lattice bias"), which tells a crack path set by
    # the lattice's directions from one set by the load. With contact on it puts particles of the
    # bottom row and of the row under the rigid wall up to 0.2 dx inside the contact radius dx/2.
    pc0[2-6]0_on|pc0[2-6]0_off|pc0[2-6]0_on_p|pc0[2-6]0_off_p)
        lpc=$(awk -v n="${c:2:3}" 'BEGIN{printf "%g", n / 1000}')
        onoff=true; [[ $c == *_off* ]] && onoff=false
        pert=0; [[ $c == *_p ]] && pert=0.2
        run "$c" precracked_plate --set fluid.spacing=2.5e-3 --set structures.0.spacing=2.46875e-3 \
            --set "structures.0.origin=[0,6.171875e-4,0]" --set structures.0.lattice_perturbation=$pert \
            --set structures.0.time_step=1e-5 --set time.dt="${PC_DT:-2.5e-4}" --set time.end="${PC_END:-0.2}" \
            --set "fluid.walls.0.tank.min=[0.25,0,0]" --set "structures.0.precracks.0.edge_v=[0,$lpc,0]" \
            --set coupling.contact.enabled=$onoff ;;
    *) echo "unknown case '$c'" >&2; exit 1 ;;
  esac
done

/usr/bin/python3 "$ROOT/validation/coupling/report.py" "$OUT" "$ROOT"
