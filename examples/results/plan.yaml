# The committed studies of examples/results: one folder each, the drake-catch version
# that made its records, and the steps that re-make it from a clean clone:
#   drake-catch experiment plan --out DIR [--study NAME ...]
# Each step runs in this folder (so ../scenarios/ is examples/scenarios/): `run` is a
# drake-catch command line, or a Python script's when it starts with python; {out} is
# DIR/NAME and {work} a scratch folder beside it. Afterwards each study's summary is
# compared with the committed one. Newest first; held-out seeds (100000 and up) only.
studies:
  - name: paper_lab_bottom_row
    question: "The paper's lab with colour and depth in step at the bottom row (the sourced range's other end), both of the paper's CNNs retrained there by its recipe: the four pipelines on the same 400 held-out throws"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "200",
              --entry, colour+ballistic, colour+ballistic, ../scenarios/paper_lab_bottom_row.yaml,
              --entry, colour+cnn, colour+cnn, ../scenarios/paper_lab_bottom_row.yaml,
              --entry, cnn+cnn, cnn+cnn, ../scenarios/paper_lab_bottom_row.yaml,
              --entry, colour+ekf, colour+ekf, ../scenarios/paper_lab_bottom_row.yaml]
  - name: paper_lab_ballistic_needs
    question: "What the paper's ballistic fit needs in the paper's lab: the camera's timing and drag off together, and the radar too"
    made_with: 0.13.0
    steps:
      - run: [experiment, budget, --out, "{out}", --scenario, ../scenarios/paper_lab.yaml,
              --throws-per-distance, "20", --pipelines, colour+ballistic,
              --source, timing and drag, camera.rolling_shutter_readout_s=0,
              camera.colour_depth_offset_s=0, drag_coefficient=0,
              --source, timing and drag and radar, camera.rolling_shutter_readout_s=0,
              camera.colour_depth_offset_s=0, drag_coefficient=0, perception.radar=false]
  - name: paper_lab_budget
    question: "The paper's lab's error budget: each source turned off on its own for the four pipelines, and colour and depth in step at either end of the frame, on the same 40 held-out throws"
    made_with: 0.13.0
    steps:
      - run: [experiment, budget, --out, "{out}", --scenario, ../scenarios/paper_lab.yaml,
              --throws-per-distance, "20", --pipelines, colour+ballistic, colour+cnn,
              cnn+cnn, colour+ekf,
              --source, camera timing, camera.rolling_shutter_readout_s=0,
              camera.colour_depth_offset_s=0,
              --source, depth blur, camera.depth_exposure_s=0,
              --source, radar, perception.radar=false,
              --source, calibration, calibration_error_scale=0,
              --source, processing latency, latency_s=0,
              --source, drag, drag_coefficient=0,
              --variant, in step at the top row, camera.colour_depth_offset_s=0,
              --variant, in step at the bottom row, camera.colour_depth_offset_s=-0.03]
  - name: paper_lab
    question: "The paper's lab (issue 33): the paper's three pipelines and colour + EKF on the same held-out throws, both CNNs retrained there"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "200",
              --entry, colour+ballistic, colour+ballistic, ../scenarios/paper_lab.yaml,
              --entry, colour+cnn, colour+cnn, ../scenarios/paper_lab.yaml,
              --entry, cnn+cnn, cnn+cnn, ../scenarios/paper_lab.yaml,
              --entry, colour+ekf, colour+ekf, ../scenarios/paper_lab.yaml]
  - name: oracle_gap
    question: "Colour + EKF with the lab's measured prior over crossings, beside the oracle and colour + EKF without it, on the same 400 held-out throws (issue 34)"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "200",
              --entry, oracle, oracle, ../scenarios/robot_safety_off.yaml,
              --entry, colour+ekf, colour+ekf, ../scenarios/robot_safety_off.yaml,
              --entry, colour+ekf identified, colour+ekf,
              ../scenarios/identified_flight_safety_off.yaml,
              --entry, "colour+ekf identified, crossing prior", colour+ekf,
              ../scenarios/identified_flight_prior_safety_off.yaml]
  - name: all_pipelines
    question: "Every pipeline, the paper's and ours, on the same 400 held-out throws (safety layer off)"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "200",
              --entry, oracle, oracle, ../scenarios/robot_safety_off.yaml,
              --entry, colour+ballistic, colour+ballistic, ../scenarios/robot_safety_off.yaml,
              --entry, colour+cnn, colour+cnn, ../scenarios/robot_safety_off.yaml,
              --entry, cnn+cnn, cnn+cnn, ../scenarios/robot_safety_off.yaml,
              --entry, "cnn+cnn, predictor on cnn tracks", cnn+cnn, ../scenarios/cnn_tracks_predictor_safety_off.yaml,
              --entry, "cnn+cnn, long predictor on cnn tracks", cnn+cnn, ../scenarios/cnn_tracks_long_predictor_safety_off.yaml,
              --entry, "cnn+cnn, long predictor on the mix", cnn+cnn, ../scenarios/mix_long_predictor_safety_off.yaml,
              --entry, "colour+cnn, long predictor on the mix", colour+cnn, ../scenarios/mix_long_predictor_safety_off.yaml,
              --entry, colour+ekf, colour+ekf, ../scenarios/robot_safety_off.yaml,
              --entry, "colour+ekf identified", colour+ekf, ../scenarios/identified_flight_safety_off.yaml,
              --entry, cnn_mask+cnn, cnn_mask+cnn, ../scenarios/robot_safety_off.yaml,
              --entry, "colour+cnn long", colour+cnn, ../scenarios/cnn_mask_long_predictor_safety_off.yaml,
              --entry, "cnn_mask+cnn long", cnn_mask+cnn, ../scenarios/cnn_mask_long_predictor_safety_off.yaml]
  - name: objects_padded
    question: "The objects the bare cup loses, in the padded cup: oracle and colour + EKF"
    made_with: 0.13.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/padded_basket.yaml,
              --param, throw.object, --values, piglet, foam_ball, bottle,
              --pipelines, oracle, colour+ekf, --throws-per-distance, "50",
              --playbacks, "1"]
  - name: tennis_ball_cnn
    question: "The tennis ball in the padded cup: its own segmenter and CNN predictors against the EKF and the Piglet-trained predictor"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, oracle, oracle, ../scenarios/tennis_ball_padded.yaml,
              --entry, colour+ekf, colour+ekf, ../scenarios/tennis_ball_padded.yaml,
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/tennis_ball_padded.yaml,
              --entry, colour+cnn_piglet, colour+cnn, ../scenarios/tennis_ball_padded.yaml,
              --entry, cnn_mask+cnn, cnn_mask+cnn, ../scenarios/tennis_ball_padded_cnn.yaml,
              --entry, cnn_mask+cnn_long, cnn_mask+cnn, ../scenarios/tennis_ball_padded_long_cnn.yaml]
  - name: tennis_ball_paper_cnns
    question: "The tennis ball: the paper's cnn + cnn with both networks retrained on it"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/tennis_ball_padded.yaml,
              --entry, cnn_mask+cnn, cnn_mask+cnn, ../scenarios/tennis_ball_padded_cnn.yaml,
              --entry, cnn+cnn, cnn+cnn, ../scenarios/tennis_ball_padded_cnn_localizer.yaml]
  - name: foam_ball_cnn_mask
    question: "The foam ball in the bare cup: its own segmenter against the colour filter"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, colour+ekf, colour+ekf, ../scenarios/foam_ball.yaml,
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/foam_ball.yaml]
  - name: foam_ball_paper_cnns
    question: "The foam ball: its own CNN predictors, and the paper's cnn + cnn with both networks its own"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/foam_ball.yaml,
              --entry, cnn_mask+cnn_long, cnn_mask+cnn, ../scenarios/foam_ball_long_cnn.yaml,
              --entry, cnn_mask+cnn, cnn_mask+cnn, ../scenarios/foam_ball_cnn.yaml,
              --entry, cnn+cnn, cnn+cnn, ../scenarios/foam_ball_cnn_localizer.yaml]
  - name: bottle_identified
    question: "The bottle in the padded cup: the EKF with the bottle's identified flight model"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/bottle_padded.yaml,
              --entry, cnn_mask+ekf_identified, cnn_mask+ekf, ../scenarios/bottle_padded_identified.yaml]
  - name: bottle_cnn
    question: "The bottle: its own CNN predictors behind the Piglet-trained segmenter"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/bottle_padded.yaml,
              --entry, cnn_mask+cnn, cnn_mask+cnn, ../scenarios/bottle_padded_cnn.yaml,
              --entry, cnn_mask+cnn_long, cnn_mask+cnn, ../scenarios/bottle_padded_long_cnn.yaml]
  - name: bottle_paper_cnns
    question: "The bottle: the paper's cnn + cnn with both networks retrained on it"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/bottle_padded.yaml,
              --entry, cnn_mask+cnn, cnn_mask+cnn, ../scenarios/bottle_padded_cnn.yaml,
              --entry, cnn+cnn, cnn+cnn, ../scenarios/bottle_padded_cnn_localizer.yaml]
  - name: bottle_spread
    question: "The bottle: the EKF told that each camera point lies 4.8 cm from the centre of mass"
    made_with: 0.13.0
    steps:
      - run: [experiment, compare, --out, "{out}", --throws-per-distance, "50",
              --entry, cnn_mask+ekf, cnn_mask+ekf, ../scenarios/bottle_padded.yaml,
              --entry, cnn_mask+ekf_spread, cnn_mask+ekf, ../scenarios/bottle_padded_offset_spread.yaml]
  - name: objects
    question: "Each object in the default cell (sprung basket, safety layer on): oracle and colour + EKF"
    made_with: 0.13.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --param, throw.object,
              --values, piglet, tennis_ball, foam_ball, bottle,
              --pipelines, oracle, colour+ekf, --throws-per-distance, "50",
              --playbacks, "1"]
  - name: sweep_drag
    question: "The paper's ballistic fit against the Piglet's drag coefficient"
    made_with: 0.13.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --param, drag_coefficient,
              --values, "0", "0.25", "0.5", "0.75", "1.0", --pipelines, colour+ballistic,
              --throws-per-distance, "10", --playbacks, "1"]
  - name: sweep_radar_no_drag
    question: "The ballistic fit on a drag-free Piglet, with and without the radar's points"
    made_with: 0.13.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/drag0.yaml,
              --param, perception.radar, --values, "true", "false",
              --pipelines, colour+ballistic, --throws-per-distance, "10",
              --playbacks, "0"]
  - name: measured_latency_identified
    question: "Colour + EKF with the identified flight model at our chain's measured latency"
    made_with: 0.9.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/identified_flight_safety_off.yaml,
              --param, predictor.latency.preset, --values, measured,
              --pipelines, colour+ekf, --throws-per-distance, "200",
              --playbacks, "0"]
  - name: calibrated_lab
    question: "Colour + EKF through the calibrated camera with the flight model identified through it"
    made_with: 0.9.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --scenario, ../scenarios/calibrated_lab_safety_off.yaml,
              --throws-per-distance, "200", --pipelines, colour+ekf,
              --playbacks, "0"]
  - name: measured_latency_calibrated_lab
    question: "The calibrated lab at our chain's measured latency"
    made_with: 0.9.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/calibrated_lab_safety_off.yaml,
              --param, predictor.latency.preset, --values, measured,
              --pipelines, colour+ekf, --throws-per-distance, "200",
              --playbacks, "0"]
  - name: error_calibration
    question: "What the camera's calibration error costs colour + EKF (identified flight): the source off"
    made_with: 0.9.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/identified_flight_safety_off.yaml,
              --param, calibration_error_scale, --values, "0",
              --pipelines, colour+ekf, --throws-per-distance, "40",
              --playbacks, "0"]
  - name: error_depth_noise
    question: "What depth noise costs colour + EKF (identified flight): the source off"
    made_with: 0.9.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/identified_flight_safety_off.yaml,
              --param, depth_noise_scale, --values, "0", --pipelines, colour+ekf,
              --throws-per-distance, "40", --playbacks, "0"]
  - name: error_exposure
    question: "What motion blur costs colour + EKF (identified flight): the source off"
    made_with: 0.9.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/identified_flight_safety_off.yaml,
              --param, exposure_s, --values, "0", --pipelines, colour+ekf,
              --throws-per-distance, "40", --playbacks, "0"]
  - name: rigid_basket
    question: "The paper's rigid cup with the drives' reflected inertia (safety layer off, every violation recorded)"
    made_with: 0.8.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --scenario, ../scenarios/rigid_basket_safety_off.yaml,
              --throws-per-distance, "200", --pipelines, oracle, colour+ekf,
              --playbacks, "1"]
  - name: sprung_basket
    question: "The sprung basket (the default), safety layer off, every violation recorded"
    made_with: 0.8.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --scenario, ../scenarios/robot_safety_off.yaml,
              --throws-per-distance, "200", --pipelines, oracle, colour+ekf,
              --playbacks, "1"]
  - name: sprung_basket_safety_on
    question: "The sprung basket with Franka's safety layer on (the default scenario)"
    made_with: 0.8.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --throws-per-distance, "50",
              --pipelines, oracle, colour+ekf, --playbacks, "0"]
  - name: measured_latency
    question: "Colour + EKF at our chain's measured latency, sprung basket, safety layer off"
    made_with: 0.8.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/robot_safety_off.yaml,
              --param, predictor.latency.preset, --values, measured,
              --pipelines, colour+ekf, --throws-per-distance, "200",
              --playbacks, "1"]
  - name: robot_safety_off
    question: "Franka's safety layer off (violations recorded), the cushioning catch off and on"
    made_with: 0.7.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --scenario, ../scenarios/robot_safety_off.yaml,
              --param, controller.cushion.enabled, --values, "false", "true",
              --pipelines, oracle, colour+ekf, --throws-per-distance, "200",
              --playbacks, "1"]
  - name: robot_safety_on
    question: "Franka's safety layer on (a violation ends the throw), the cushioning catch off and on"
    made_with: 0.7.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --param, controller.cushion.enabled,
              --values, "false", "true", --pipelines, oracle, colour+ekf,
              --throws-per-distance, "100", --playbacks, "1"]
  - name: latency
    question: "Compute time per stage and for the whole chain, per pipeline (alone on an idle machine)"
    made_with: 0.6.0
    steps:
      - run: [experiment, latency, --out, "{out}", --throws-per-distance, "2"]
  - name: objects_cnn
    question: "The paper's Piglet-trained CNNs on the other objects"
    made_with: 0.6.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --param, throw.object,
              --values, tennis_ball, foam_ball, bottle, --pipelines, colour+cnn, cnn+cnn,
              --throws-per-distance, "15", --playbacks, "0"]
  - name: option_side_camera
    question: "A hardware option of the paper's (a second camera beside the cell) for colour + EKF"
    made_with: 0.4.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --scenario, ../scenarios/side_camera.yaml,
              --throws-per-distance, "40", --pipelines, colour+ekf,
              --playbacks, "1"]
  - name: option_camera_60fps
    question: "A hardware option of the paper's (the D435 at 60 fps) for colour + EKF"
    made_with: 0.4.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --scenario, ../scenarios/camera_60fps.yaml,
              --throws-per-distance, "40", --pipelines, colour+ekf,
              --playbacks, "1"]
  - name: option_calibrated_camera
    question: "A hardware option of the paper's (a calibrated camera) for colour + EKF"
    made_with: 0.4.0
    steps:
      - run: [experiment, catch-rate, --out, "{out}", --scenario, ../scenarios/calibrated_camera.yaml,
              --throws-per-distance, "40", --pipelines, colour+ekf,
              --playbacks, "1"]
  - name: tof
    question: "The paper's Table I: time of flight per distance (the oracle's throws)"
    made_with: 0.2.0
    steps:
      - run: [experiment, tof, --out, "{out}", --throws-per-distance, "200",
              --playbacks, "1"]
  - name: sweep_latency
    question: "Catch rate against a fixed processing latency, 0-200 ms"
    made_with: 0.2.0
    steps:
      - run: [experiment, sweep, --out, "{out}", --param, latency_s,
              --values, "0", "0.05", "0.1", "0.15", "0.2", --pipelines, oracle, colour+ekf,
              --throws-per-distance, "10", --playbacks, "1"]
  - name: localizer_comparison
    question: "The localisers on fresh frames: motion blur, lab conditions, each object"
    steps:
      - run: [evaluate-localizers, --out, "{out}",
              --samples, "300", --seed, "31", --exposures-ms, "0", "10", "20", "30"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_lab_conditions,
              --samples, "300", --seed, "31", --environments, "64"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_tennis_ball,
              --scenario, ../scenarios/tennis_ball_padded_cnn_localizer.yaml,
              --localizers, colour, cnn, cnn_mask, --samples, "200",
              --seed, "31"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_tennis_ball_piglet_networks,
              --scenario, ../scenarios/tennis_ball_piglet_networks.yaml,
              --localizers, cnn_mask, cnn, --samples, "200", --seed, "31"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_foam_ball,
              --scenario, ../scenarios/foam_ball_cnn_localizer.yaml,
              --localizers, colour, cnn, cnn_mask, --samples, "200",
              --seed, "31"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_foam_ball_piglet_networks,
              --scenario, ../scenarios/foam_ball_piglet_networks.yaml,
              --localizers, cnn_mask, cnn, --samples, "200", --seed, "31"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_bottle,
              --scenario, ../scenarios/bottle_padded_cnn_localizer.yaml,
              --localizers, colour, cnn, cnn_mask, --samples, "200",
              --seed, "31"]
      - run: [evaluate-localizers, --out, "{out}", --name, localizer_comparison_bottle_piglet_networks,
              --scenario, ../scenarios/bottle_piglet_networks.yaml,
              --localizers, colour, cnn, cnn_mask, --samples, "200",
              --seed, "31"]
  - name: predictor_cross_evaluation
    question: "Every shipped predictor on every trajectory dataset's test tracks"
    steps:
      - run: [dataset, trajectories, --out, "{work}/colour_s1",
              --localizer, colour, --seed, "1", --workers, "2"]
      - run: [dataset, trajectories, --out, "{work}/cnn_s31", --localizer, cnn,
              --seed, "31", --workers, "2"]
      - run: [dataset, trajectories, --out, "{work}/tennis_ball_s41",
              --localizer, cnn_mask, --seed, "41", --workers, "2",
              --scenario, ../scenarios/tennis_ball_padded.yaml]
      - run: [dataset, trajectories, --out, "{work}/bottle_s51",
              --localizer, cnn_mask, --seed, "51", --workers, "2",
              --scenario, ../scenarios/bottle_padded.yaml]
      - run: [dataset, trajectories, --out, "{work}/foam_ball_s61",
              --localizer, cnn_mask, --seed, "61", --workers, "2",
              --scenario, ../scenarios/foam_ball.yaml]
      - run: [python, ../../benchmarks/predictor_cross_evaluation.py,
              --data, "{work}/colour_s1", "{work}/cnn_s31", --out, "{out}/predictor_cross_evaluation"]
      - run: [python, ../../benchmarks/predictor_cross_evaluation.py,
              --data, "{work}/tennis_ball_s41", --out, "{out}/predictor_cross_evaluation_tennis_ball"]
      - run: [python, ../../benchmarks/predictor_cross_evaluation.py,
              --data, "{work}/bottle_s51", --out, "{out}/predictor_cross_evaluation_bottle"]
      - run: [python, ../../benchmarks/predictor_cross_evaluation.py,
              --data, "{work}/foam_ball_s61", --out, "{out}/predictor_cross_evaluation_foam_ball"]
  - name: cnn_accuracy
    question: "The shipped CNNs on fresh data (dataset seed 2) beside the paper's baselines and our EKF"
    steps:
      - run: [python, ../../benchmarks/cnn_accuracy.py, --seed, "2"]
        stdout: cnn_accuracy_seed2.json
  - name: gym_policies
    question: "DrakeCatch-v0: a random goal against following the EKF's estimate"
    steps:
      - run: [python, ../../benchmarks/gym_policies.py, --throws, "100"]
        stdout: output.txt
