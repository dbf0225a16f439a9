name: puma560
description: Unimation PUMA 560 six-revolute-joint industrial arm, modified DH, Armstrong-Khatib-Burdick (1986) inertial parameters
source: >-
  Every number is copied from Peter Corke, Robotics Toolbox for MATLAB (RTB),
  script mdl_puma560akb.m (model "Puma560-AKB", already in modified DH:
  Link([theta d a alpha sigma], 'modified'), i.e. a and alpha are a(i-1),
  alpha(i-1)), repository petercorke/robotics-toolbox-matlab, file
  models/mdl_puma560akb.m (commits ffa0b769071ebb11a16ae00f20979f96ff6d8078 and
  c0414b98ce6bfe3d0f80f6128d1331852a01245d; the older top-level mdl_puma560akb.m,
  commit 26ae66cf14fd6bfd5053148a5cc52deaf0ed389a, has the same numbers).
  That script cites B. Armstrong, O. Khatib and J. Burdick, "The Explicit
  Dynamic Model and Inertial Parameters of the PUMA 560 Arm", Proc. IEEE Int.
  Conf. Robotics and Automation, San Francisco, 1986, pp. 510-518.
  No conversion was needed: kinematics, masses, centres of mass (link frame
  {i}) and inertias about the centre of mass (axes of frame {i}) are used as
  given; RTB's I = [Ixx Iyy Izz Ixy Iyz Ixz] has all products of inertia zero.
  Left out: motor (armature) inertias Jm = [291e-6, 409e-6, 299e-6, 35e-6,
  35e-6, 35e-6] kg m^2 and gear ratios G = [-62.6111, 107.815, -53.7063,
  76.0364, 71.923, 76.686], which this format has no field for. Friction is
  not given: the source states viscous and Coulomb friction are "unknown", so
  no friction entries are written. The source defines no tool frame, so none
  is given. Link 1 carries only Izz = 0.35 and mass 0 (AKB give no mass or
  centre of mass for it; only its inertia about axis 1 matters).
  Joint ranges (limits: lower, upper) are the qlim of the same toolbox's
  models/mdl_puma560.m (commit c0414b98ce6bfe3d0f80f6128d1331852a01245d,
  which cites Wang and Chen, IEEE Trans. Robotics and Automation 7(4), 1991):
  [-160 160; -45 225; -225 45; -110 170; -100 100; -266 266] deg, given there
  for its standard-DH model (Paul's twist signs). This file's modified-DH
  model (Lee's signs, the negative of Paul's) turns joints 2 and 3 the other
  way: checked numerically (tests/model/test_robot_files.py), this file's arm
  at q puts every joint axis and the wrist centre (to 1.3 mm, the two models'
  d4) where the standard-DH arm puts them at q + (180, 180, 180, 0, 0, 0) deg;
  the 180 on joint 1 only turns the base frame's x0 (a convention), those on
  joints 2 and 3 are not conventions. So the ranges of joints 2 and 3 are
  shifted by -180 deg (joint 3 then one turn up, the branch that holds this
  model's poses), which negates them: [-225, 45] and [-45, 225] deg (this
  model's arm-up pose, q2 = -90, q3 = +90 deg, lies inside them; copied
  unchanged, as some copies of this model do, it would not). Joints 1, 4, 5 and 6 keep the toolbox's ranges: their axes point the
  same way in both models, and the zeros of joints 1 and 6 (the base's x0
  and the flange's x6) are conventions that geometry cannot check; both
  toolbox models centre the range of joint 1 on its zero. Written as
  degrees times pi/180 (radians). Neither toolbox model gives joint rates,
  accelerations or motor torque limits (only friction, gear ratios and motor
  inertias), so effort, velocity and acceleration are left out.
gravity: earth
joints:
  # RTB row:    theta  d        a        alpha
  - type: revolute    # joint 1 (waist)
    a: 0
    alpha: 0
    d: 0
    theta: 0
    mass: 0
    com: [0, 0, 0]
    inertia: {xx: 0, yy: 0, zz: 0.35, xy: 0, xz: 0, yz: 0}
    limits: {lower: -160*pi/180, upper: 160*pi/180}
  - type: revolute    # joint 2 (shoulder)
    a: 0
    alpha: -pi/2
    d: 0.2435
    theta: 0
    mass: 17.4
    com: [0.068, 0.006, -0.016]
    inertia: {xx: 0.13, yy: 0.524, zz: 0.539, xy: 0, xz: 0, yz: 0}
    limits: {lower: -225*pi/180, upper: 45*pi/180}
  - type: revolute    # joint 3 (elbow)
    a: 0.4318
    alpha: 0
    d: -0.0934
    theta: 0
    mass: 4.8
    com: [0, -0.070, 0.014]
    inertia: {xx: 0.066, yy: 0.0125, zz: 0.066, xy: 0, xz: 0, yz: 0}
    limits: {lower: -45*pi/180, upper: 225*pi/180}
  - type: revolute    # joint 4 (wrist roll)
    a: -0.0203
    alpha: pi/2
    d: 0.4331
    theta: 0
    mass: 0.82
    com: [0, 0, -0.019]
    inertia: {xx: 1.8e-3, yy: 1.8e-3, zz: 1.3e-3, xy: 0, xz: 0, yz: 0}
    limits: {lower: -110*pi/180, upper: 170*pi/180}
  - type: revolute    # joint 5 (wrist bend)
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 0.34
    com: [0, 0, 0]
    inertia: {xx: 0.3e-3, yy: 0.3e-3, zz: 0.4e-3, xy: 0, xz: 0, yz: 0}
    limits: {lower: -100*pi/180, upper: 100*pi/180}
  - type: revolute    # joint 6 (flange roll)
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: {xx: 0.15e-3, yy: 0.15e-3, zz: 0.04e-3, xy: 0, xz: 0, yz: 0}
    limits: {lower: -266*pi/180, upper: 266*pi/180}
