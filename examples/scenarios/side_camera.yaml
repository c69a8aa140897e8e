# A second D435 beside the interception plane (the scenario's side_camera mount: 1.5 m to
# +X, looking across the end of the flight), located by the colour filter; everything
# else at the defaults.
perception:
  side_camera: true
