#!/usr/bin/env bash
# The published experiments of the README, on the held-out block (seeds 100000 and up).
# Each command resumes where it stopped; `drake-catch report DIR` rebuilds a report.
set -euo pipefail
cd "$(dirname "$0")"
DC=../../.venv/bin/drake-catch
$DC experiment catch-rate --out catch_rate --throws 200 --playbacks 2
# tof's 400 throws are the catch-rate run's oracle throws (the same seeds and scenario):
# here its records.jsonl was started from those records, and the run found them done.
# Run in an empty folder, it simulates them again and writes the same records.
$DC experiment tof --out tof --throws 200 --playbacks 1
$DC experiment sweep --out sweep_latency --param latency_s --values 0 0.05 0.1 0.15 0.2 \
    --pipelines oracle colour+ekf --throws 10 --playbacks 1
$DC experiment sweep --out sweep_drag --param drag_coefficient --values 0 0.25 0.5 0.75 1.0 \
    --pipelines colour+ballistic --throws 10 --playbacks 1
# Timings: alone on an idle machine.
$DC experiment latency --out latency --throws 2
# Diagnosis of the ballistic fit: a drag-free Piglet, with and without the radar's points.
$DC experiment sweep --out sweep_radar_no_drag --scenario ../scenarios/drag0.yaml --param perception.radar \
    --values true false --pipelines colour+ballistic --throws 10 --playbacks 0
# drake-catch 0.3.0 (issue 9): the sensors against ground truth on the same held-out
# throws: the oracle, colour + EKF (paper latency, then our measured latency) and the
# paper's ballistic fit. The oracle and ballistic records were simulated at commit
# f985d4a, whose code for those two pipelines is the same as 7552edb's, which simulated
# the colour + EKF records (its publish policy differs); the run resumed from them.
$DC experiment catch-rate --out sensors_vs_oracle --throws 200 \
    --pipelines oracle colour+ekf colour+ballistic --playbacks 2
$DC experiment sweep --out sweep_measured_latency --param predictor.latency.preset \
    --values measured --pipelines colour+ekf --throws 200 --playbacks 1
# What each error source costs colour + EKF (off, then the default); made at caea8d2.
for p in "calibration_error_scale 0 1" "depth_noise_scale 0 1" "exposure_s 0 0.01"; do
    set -- $p
    $DC experiment sweep --out "sweep_error_$1" --param "$1" --values "$2" "$3" \
        --pipelines colour+ekf --throws 20 --playbacks 0
done
# drake-catch 0.4.0 (issue 9): the camera-first EKF on the same held-out throws, paper
# latency (with the oracle again) and our measured latency; then the hardware options
# (the first 40 throws per distance), each against the default on the same seeds.
$DC experiment catch-rate --out sensors_vs_oracle_0.4 --throws 200 --pipelines oracle colour+ekf \
    --playbacks 2
$DC experiment sweep --out sweep_measured_latency_0.4 --param predictor.latency.preset \
    --values measured --pipelines colour+ekf --throws 200 --playbacks 1
for cfg in side_camera camera_60fps calibrated_camera; do
    $DC experiment catch-rate --out "option_$cfg" --scenario "../scenarios/$cfg.yaml" --throws 40 \
        --pipelines colour+ekf --playbacks 1
done
# drake-catch 0.5.0 (issue 9): the arm follows the nearest feasible command instead of
# braking every joint; the oracle, colour + EKF and the paper's colour + ballistic on the
# same held-out throws, paper latency, then colour + EKF with our measured latency. The
# option was the default when these ran (from commit 82162c3 until 112d315 turned it off), so
# today they need --scenario ../scenarios/nearest_feasible.yaml (and 0.5.0's code).
$DC experiment catch-rate --out sensors_vs_oracle_0.5 --throws 200 \
    --pipelines oracle colour+ekf colour+ballistic --playbacks 2
$DC experiment sweep --out sweep_measured_latency_0.5 --param predictor.latency.preset \
    --values measured --pipelines colour+ekf --throws 200 --playbacks 1
# drake-catch 0.6.0 (issue 9): the recursive EKF, the default arm; paper latency with the
# oracle, then our measured latency (re-timed: examples/results/latency, run first,
# alone on an idle machine).
$DC experiment latency --out latency --throws 2
$DC experiment catch-rate --out sensors_vs_oracle_0.6 --throws 200 --pipelines oracle colour+ekf \
    --playbacks 2
$DC experiment sweep --out sweep_measured_latency_0.6 --param predictor.latency.preset \
    --values measured --pipelines colour+ekf --throws 200 --playbacks 1
# drake-catch 0.6.0 (issue 12): each object, the oracle and colour + EKF, the first 50
# held-out throws per distance; then the paper's CNNs on the other objects (20 per
# distance), trained on Piglet only.
$DC experiment sweep --out objects --param throw.object \
    --values piglet tennis_ball foam_ball bottle --pipelines oracle colour+ekf --throws 50 \
    --playbacks 1
$DC experiment sweep --out objects_cnn --param throw.object --values tennis_ball foam_ball bottle \
    --pipelines colour+cnn cnn+cnn --throws 20 --playbacks 0
# drake-catch 0.7.0 (issue 13): Piglet's stated plush contact; Franka's safety layer off
# (violations recorded) and on (the default: a violation ends the throw as a reflex),
# each with the cushioning catch off and on. The safety-on run takes the first 100
# held-out throws per distance of the safety-off run's 200.
$DC experiment sweep --out robot_safety_off_0.7 --scenario ../scenarios/robot_safety_off.yaml \
    --param controller.cushion.enabled --values false true --pipelines oracle colour+ekf \
    --throws 200 --playbacks 1
$DC experiment sweep --out robot_safety_on_0.7 --param controller.cushion.enabled \
    --values false true --pipelines oracle colour+ekf --throws 100 --playbacks 1
# drake-catch 0.8.0 (issue 13): the drives' reflected inertia in the Panda model. The
# paper's rigid cup (run before the sprung basket existed, as robot_safety_off.yaml; the
# same scenario is now rigid_basket_safety_off.yaml) and the sprung basket (the default),
# both with Franka's safety layer off: every violation is recorded, and a throw with one
# would have ended as a reflex with the layer on.
$DC experiment catch-rate --out rigid_basket_0.8 --scenario ../scenarios/rigid_basket_safety_off.yaml \
    --throws 200 --pipelines oracle colour+ekf --playbacks 1
$DC experiment catch-rate --out sprung_basket_0.8 --scenario ../scenarios/robot_safety_off.yaml \
    --throws 200 --pipelines oracle colour+ekf --playbacks 1
# The safety layer on (the default scenario), the first 50 held-out throws per distance:
# each record is what the safety-off run's record of the same throw gives.
$DC experiment catch-rate --out sprung_basket_safety_on_0.8 --throws 50 \
    --pipelines oracle colour+ekf --playbacks 0
# Colour + EKF at our chain's measured latency, the sprung basket, safety layer off.
$DC experiment sweep --out sweep_measured_latency_0.8 --scenario ../scenarios/robot_safety_off.yaml \
    --param predictor.latency.preset --values measured --pipelines colour+ekf --throws 200 \
    --playbacks 1
# The paper's CNN pipelines with the sprung basket (safety layer off; issue 10's numbers
# at 0.8.0).
$DC experiment catch-rate --out cnn_sprung_basket_0.8 --scenario ../scenarios/robot_safety_off.yaml \
    --throws 200 --pipelines colour+cnn cnn+cnn --playbacks 0
# drake-catch 0.9.0 (issue 9): the EKF with the flight model identify-flight measured
# (identified_flight.yaml: through the default sensors; calibrated_lab.yaml: through the
# calibrated camera), the same 400 held-out throws, safety layer off; the paper's
# ballistic fit (unchanged) on them; what each error source costs (the first 40 held-out
# throws per distance, each source off; the default is identified_flight_0.9's records).
# The two identifications write whole scenarios; identified_flight.yaml and
# calibrated_lab.yaml keep only the keys they set (and the *_safety_off.yaml files add
# judge.robot_safety: false).
$DC identify-flight --out identified.yaml --throws 40 --seed 1000
$DC calibrate --out calibrated.yaml --stations 80 --seed 0
$DC identify-flight --scenario calibrated.yaml --out lab.yaml --throws 40 --seed 1000
$DC experiment catch-rate --out identified_flight_0.9 --scenario ../scenarios/identified_flight_safety_off.yaml \
    --throws 200 --pipelines colour+ekf --playbacks 0
$DC experiment sweep --out sweep_measured_latency_identified_0.9 \
    --scenario ../scenarios/identified_flight_safety_off.yaml --param predictor.latency.preset \
    --values measured --pipelines colour+ekf --throws 200 --playbacks 0
$DC experiment catch-rate --out ballistic_0.9 --scenario ../scenarios/robot_safety_off.yaml \
    --throws 200 --pipelines colour+ballistic --playbacks 0
$DC experiment catch-rate --out calibrated_lab_0.9 --scenario ../scenarios/calibrated_lab_safety_off.yaml \
    --throws 200 --pipelines colour+ekf --playbacks 0
$DC experiment sweep --out sweep_measured_latency_calibrated_lab_0.9 \
    --scenario ../scenarios/calibrated_lab_safety_off.yaml --param predictor.latency.preset \
    --values measured --pipelines colour+ekf --throws 200 --playbacks 0
for p in calibration_error_scale depth_noise_scale exposure_s; do
    $DC experiment sweep --out "sweep_error_${p}_0.9" --scenario ../scenarios/identified_flight_safety_off.yaml \
        --param "$p" --values 0 --pipelines colour+ekf --throws 40 --playbacks 0
done
# drake-catch 0.10.0 (issue 10): the cnn_mask localiser (ours) on the same 400 held-out
# throws, with the paper's CNN predictor and with the long-window predictor trained on
# cnn_mask tracks; safety layer off. The localisers side by side on fresh frames (the
# blur sweep) are written to models/ by:
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison.json --samples 300 \
#       --seed 31 --exposures-ms 0 10 20 30
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_lab_conditions.json \
#       --samples 300 --seed 31 --environments 64
$DC experiment catch-rate --out cnn_mask_0.10 --scenario ../scenarios/robot_safety_off.yaml \
    --throws 200 --pipelines cnn_mask+cnn --playbacks 0
$DC experiment catch-rate --out cnn_mask_long_predictor_0.10 \
    --scenario ../scenarios/cnn_mask_long_predictor_safety_off.yaml --throws 200 --pipelines cnn_mask+cnn \
    --playbacks 0
$DC experiment catch-rate --out long_predictor_colour_0.10 \
    --scenario ../scenarios/cnn_mask_long_predictor_safety_off.yaml --throws 200 --pipelines colour+cnn \
    --playbacks 0
# drake-catch 0.11.0 (issue 10): every pipeline on the same 400 held-out throws in one
# report, safety layer off. The paper's cnn localiser was retrained in one 55-minute
# command (models/cnn_localizer.md), so cnn+cnn is simulated here; the other entries'
# records are taken from the runs above, each after today's code re-simulated 3 of them
# and reproduced them (outcomes equal, numbers within 5 % + 0.005: another CPU rounds
# differently).
$DC experiment compare --out all_pipelines_0.11 --throws 200 \
    --entry oracle oracle ../scenarios/robot_safety_off.yaml \
    --entry colour+ballistic colour+ballistic ../scenarios/robot_safety_off.yaml \
    --entry colour+cnn colour+cnn ../scenarios/robot_safety_off.yaml \
    --entry cnn+cnn cnn+cnn ../scenarios/robot_safety_off.yaml \
    --entry colour+ekf colour+ekf ../scenarios/robot_safety_off.yaml \
    --entry "colour+ekf identified" colour+ekf ../scenarios/identified_flight_safety_off.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/robot_safety_off.yaml \
    --entry "colour+cnn long" colour+cnn ../scenarios/cnn_mask_long_predictor_safety_off.yaml \
    --entry "cnn_mask+cnn long" cnn_mask+cnn ../scenarios/cnn_mask_long_predictor_safety_off.yaml \
    --reuse sprung_basket_0.8 ballistic_0.9 cnn_sprung_basket_0.8 identified_flight_0.9 \
        cnn_mask_0.10 long_predictor_colour_0.10 cnn_mask_long_predictor_0.10 --verify 3
# drake-catch 0.12.0 (issue 10): the paper's cnn+cnn with its predictor trained on the
# paper's CNN localiser's tracks (models/cnn_predictor_cnn_tracks.md), and our
# long-window predictor on the same tracks (models/cnn_predictor_long_cnn_tracks.md);
# then every pipeline in one report, the paper's predictor on cnn tracks taken from the
# run before it.
$DC experiment compare --out cnn_track_predictors_0.12 --throws 200 \
    --entry cnn+cnn cnn+cnn ../scenarios/robot_safety_off.yaml \
    --entry "cnn+cnn, predictor on cnn tracks" cnn+cnn ../scenarios/cnn_tracks_predictor_safety_off.yaml \
    --entry "cnn+cnn, long predictor on cnn tracks" cnn+cnn \
        ../scenarios/cnn_tracks_long_predictor_safety_off.yaml \
    --reuse all_pipelines_0.11 --verify 3
$DC experiment compare --out all_pipelines_0.12 --throws 200 \
    --entry oracle oracle ../scenarios/robot_safety_off.yaml \
    --entry colour+ballistic colour+ballistic ../scenarios/robot_safety_off.yaml \
    --entry colour+cnn colour+cnn ../scenarios/robot_safety_off.yaml \
    --entry cnn+cnn cnn+cnn ../scenarios/robot_safety_off.yaml \
    --entry "cnn+cnn, predictor on cnn tracks" cnn+cnn ../scenarios/cnn_tracks_predictor_safety_off.yaml \
    --entry colour+ekf colour+ekf ../scenarios/robot_safety_off.yaml \
    --entry "colour+ekf identified" colour+ekf ../scenarios/identified_flight_safety_off.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/robot_safety_off.yaml \
    --entry "colour+cnn long" colour+cnn ../scenarios/cnn_mask_long_predictor_safety_off.yaml \
    --entry "cnn_mask+cnn long" cnn_mask+cnn ../scenarios/cnn_mask_long_predictor_safety_off.yaml \
    --reuse all_pipelines_0.11 cnn_track_predictors_0.12 --verify 3
# drake-catch 0.13.0 (issue 10): our long-window predictor trained on the colour filter's
# and the paper's CNN localiser's tracks together (models/cnn_predictor_long_mix.md),
# behind each of the paper's localisers, beside every pipeline above on the same throws.
$DC experiment compare --out all_pipelines_0.13 --throws 200 \
    --entry oracle oracle ../scenarios/robot_safety_off.yaml \
    --entry colour+ballistic colour+ballistic ../scenarios/robot_safety_off.yaml \
    --entry colour+cnn colour+cnn ../scenarios/robot_safety_off.yaml \
    --entry cnn+cnn cnn+cnn ../scenarios/robot_safety_off.yaml \
    --entry "cnn+cnn, predictor on cnn tracks" cnn+cnn ../scenarios/cnn_tracks_predictor_safety_off.yaml \
    --entry "cnn+cnn, long predictor on cnn tracks" cnn+cnn \
        ../scenarios/cnn_tracks_long_predictor_safety_off.yaml \
    --entry "cnn+cnn, long predictor on the mix" cnn+cnn ../scenarios/mix_long_predictor_safety_off.yaml \
    --entry "colour+cnn, long predictor on the mix" colour+cnn \
        ../scenarios/mix_long_predictor_safety_off.yaml \
    --entry colour+ekf colour+ekf ../scenarios/robot_safety_off.yaml \
    --entry "colour+ekf identified" colour+ekf ../scenarios/identified_flight_safety_off.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/robot_safety_off.yaml \
    --entry "colour+cnn long" colour+cnn ../scenarios/cnn_mask_long_predictor_safety_off.yaml \
    --entry "cnn_mask+cnn long" cnn_mask+cnn ../scenarios/cnn_mask_long_predictor_safety_off.yaml \
    --reuse all_pipelines_0.12 cnn_track_predictors_0.12 --verify 3
# drake-catch 0.13.0 (issue 12): each object again in the default cell (sprung basket,
# safety layer on), the first 50 held-out throws per distance.
$DC experiment sweep --out objects_0.13 --param throw.object \
    --values piglet tennis_ball foam_ball bottle --pipelines oracle colour+ekf --throws 50 \
    --playbacks 1
# Issue 12, after 0.13.0 (version string 0.13.0, commit 598448f on): the padded cup
# (padded_basket.yaml) for the objects the bare cup loses; the tennis ball with its own
# segmenter and the Piglet-trained paper predictor in the same cup.
$DC experiment sweep --out objects_padded_0.14 --scenario ../scenarios/padded_basket.yaml \
    --param throw.object --values piglet foam_ball bottle --pipelines oracle colour+ekf \
    --throws 50 --playbacks 1 --workers 2
$DC experiment compare --out tennis_ball_padded_0.14 --throws 50 \
    --entry oracle oracle ../scenarios/tennis_ball_padded.yaml \
    --entry colour+ekf colour+ekf ../scenarios/tennis_ball_padded.yaml \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/tennis_ball_padded.yaml \
    --entry colour+cnn colour+cnn ../scenarios/tennis_ball_padded.yaml --workers 2
# The tennis ball's own CNN predictors (models/cnn_predictor_tennis_ball.md,
# cnn_predictor_long_tennis_ball.md; trained on the tracks of
#   drake-catch dataset trajectories --out DIR --localizer cnn_mask --seed 41 --workers 2 \
#       --scenario examples/scenarios/tennis_ball_padded.yaml),
# with its segmenter: both of the paper's networks retrained for the ball. The other
# four entries are taken from tennis_ball_padded_0.14.
$DC experiment compare --out tennis_ball_cnn_0.14 --throws 50 \
    --entry oracle oracle ../scenarios/tennis_ball_padded.yaml \
    --entry colour+ekf colour+ekf ../scenarios/tennis_ball_padded.yaml \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/tennis_ball_padded.yaml \
    --entry colour+cnn_piglet colour+cnn ../scenarios/tennis_ball_padded.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/tennis_ball_padded_cnn.yaml \
    --entry cnn_mask+cnn_long cnn_mask+cnn ../scenarios/tennis_ball_padded_long_cnn.yaml \
    --reuse tennis_ball_padded_0.14 --workers 2
# The foam ball's segmenter (models/cnn_mask_localizer_foam_ball.md; its frames from
#   drake-catch dataset localization --out DIR --samples 4000 --seed 11 \
#       --scenario examples/scenarios/foam_ball.yaml)
# in the bare cup, beside the colour filter on the same throws. Its offline comparison was
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_foam_ball.json \
#       --scenario examples/scenarios/foam_ball.yaml --localizers colour cnn_mask --samples 200 --seed 31
# (replaced by the one below foam_ball_cnn_0.14, which adds the retrained CNN localiser on
# the same frames; the colour filter's and the segmenter's rows came out the same)
# and the Piglet-trained networks on the same frames (a scenario of `throw: {object: foam_ball}`):
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_foam_ball_piglet_networks.json \
#       --scenario FOAM_ONLY.yaml --localizers cnn_mask cnn --samples 200 --seed 31
$DC experiment compare --out foam_ball_cnn_mask_0.14 --throws 50 \
    --entry colour+ekf colour+ekf ../scenarios/foam_ball.yaml \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/foam_ball.yaml --workers 2
# The bottle: no network trained on it. The Piglet-trained networks on fresh bottle frames
# (a scenario of `throw: {object: bottle}`):
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_bottle_piglet_networks.json \
#       --scenario BOTTLE_ONLY.yaml --localizers colour cnn cnn_mask --samples 200 --seed 31
# and the Piglet-trained segmenter in the loop, in the padded cup; the oracle's and colour +
# EKF's records of the same seeds and scenario are objects_padded_0.14's.
$DC experiment compare --out bottle_padded_cnn_mask_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/bottle_padded.yaml --workers 2
# The bottle's flight model measured first (identify-flight, tuning seeds 1000-1039; the
# scenario file's header): the identified EKF catches fewer, 3 against 10. Run as one
# compare of three entries, stopped once its second entry had its 100 records (its third,
# colour + EKF identified, was dropped), then this command with `--reuse
# bottle_padded_cnn_mask_0.14 <the stopped run>` for the report.
#   drake-catch identify-flight --scenario ../scenarios/bottle_padded.yaml --out bottle_identified.yaml \
#       --throws 40 --seed 1000
$DC experiment compare --out bottle_identified_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/bottle_padded.yaml \
    --entry cnn_mask+ekf_identified cnn_mask+ekf ../scenarios/bottle_padded_identified.yaml \
    --reuse bottle_padded_cnn_mask_0.14 --workers 2
# The bottle's own CNN predictors (models/cnn_predictor_bottle.md, cnn_predictor_long_bottle.md;
# trained on the tracks of
#   drake-catch dataset trajectories --localizer cnn_mask --seed 51 --workers 2 \
#       --scenario examples/scenarios/bottle_padded.yaml),
# behind the Piglet-trained segmenter, against cnn_mask + EKF (reused).
$DC experiment compare --out bottle_cnn_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/bottle_padded.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/bottle_padded_cnn.yaml \
    --entry cnn_mask+cnn_long cnn_mask+cnn ../scenarios/bottle_padded_long_cnn.yaml \
    --reuse bottle_padded_cnn_mask_0.14 --workers 2
# The foam ball's own long-window CNN predictor (models/cnn_predictor_long_foam_ball.md;
# trained on the tracks of `drake-catch dataset trajectories --localizer cnn_mask --seed 61
# --workers 2 --scenario examples/scenarios/foam_ball.yaml`), against cnn_mask + EKF (reused).
$DC experiment compare --out foam_ball_cnn_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/foam_ball.yaml \
    --entry cnn_mask+cnn_long cnn_mask+cnn ../scenarios/foam_ball_long_cnn.yaml \
    --reuse foam_ball_cnn_mask_0.14 --workers 2
# The foam ball's paper-recipe CNN predictor (models/cnn_predictor_foam_ball.md; the same
# tracks, all 800 epochs) and the paper's CNN localiser retrained on the foam ball
# (models/cnn_localizer_foam_ball.md; fine-tuned on the segmenter's frames:
#   drake-catch train localizer --data DIR --out models/cnn_localizer_foam_ball.pt --augment \
#       --learning-rate 0.0003 --threads 2 --time-limit-min 25 --patience 10 \
#       --init-from models/cnn_localizer.pt
# and next to the colour filter and the segmenter on fresh frames:
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_foam_ball.json \
#       --scenario examples/scenarios/foam_ball_cnn_localizer.yaml --localizers colour cnn cnn_mask \
#       --samples 200 --seed 31),
# so cnn+cnn is the paper's learned pipeline with both networks the foam ball's own.
$DC experiment compare --out foam_ball_paper_cnns_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/foam_ball.yaml \
    --entry cnn_mask+cnn_long cnn_mask+cnn ../scenarios/foam_ball_long_cnn.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/foam_ball_cnn.yaml \
    --entry cnn+cnn cnn+cnn ../scenarios/foam_ball_cnn_localizer.yaml \
    --reuse foam_ball_cnn_0.14 --workers 2
# The bottle with the EKF told that each camera point is 4.8 cm from the centre of mass
# (predictor.ekf.camera_centre_spread_m 2.8 cm), against cnn_mask + EKF (reused).
$DC experiment compare --out bottle_spread_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/bottle_padded.yaml \
    --entry cnn_mask+ekf_spread cnn_mask+ekf ../scenarios/bottle_padded_offset_spread.yaml \
    --reuse bottle_padded_cnn_mask_0.14 --workers 1
# The paper's CNN localiser retrained on the tennis ball (models/cnn_localizer_tennis_ball.md;
# fine-tuned on its segmenter's frames, the command as for the foam ball's), next to the
# colour filter and the segmenter on fresh frames:
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_tennis_ball.json \
#       --scenario examples/scenarios/tennis_ball_padded_cnn_localizer.yaml \
#       --localizers colour cnn cnn_mask --samples 200 --seed 31
# and cnn+cnn, the paper's learned pipeline with both networks the tennis ball's own.
$DC experiment compare --out tennis_ball_paper_cnns_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/tennis_ball_padded.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/tennis_ball_padded_cnn.yaml \
    --entry cnn+cnn cnn+cnn ../scenarios/tennis_ball_padded_cnn_localizer.yaml \
    --reuse tennis_ball_cnn_0.14 --workers 2
# The paper's CNN localiser retrained on the bottle (models/cnn_localizer_bottle.md; its
# frames from `drake-catch dataset localization --out DIR --samples 4000 --seed 11
# --scenario examples/scenarios/bottle_padded.yaml --workers 2`, trained as the balls' with
# --time-limit-min 20), next to the colour filter and the Piglet-trained segmenter:
#   drake-catch evaluate-localizers --out examples/results/localizer_comparison/localizer_comparison_bottle.json \
#       --scenario examples/scenarios/bottle_padded_cnn_localizer.yaml \
#       --localizers colour cnn cnn_mask --samples 200 --seed 31
# and cnn+cnn with both networks the bottle's own.
$DC experiment compare --out bottle_paper_cnns_0.14 --throws 50 \
    --entry cnn_mask+ekf cnn_mask+ekf ../scenarios/bottle_padded.yaml \
    --entry cnn_mask+cnn cnn_mask+cnn ../scenarios/bottle_padded_cnn.yaml \
    --entry cnn+cnn cnn+cnn ../scenarios/bottle_padded_cnn_localizer.yaml \
    --reuse bottle_cnn_0.14 --workers 2
