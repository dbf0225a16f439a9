# joint 1 'limits.lower' is written in degrees ('-170deg'): angles are in rad
name: limit_in_degrees
gravity: [0, 0, -9.81]
joints:
  - type: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    mass: 1.0
    com: [0, 0, 0]
    limits: {lower: -170deg, upper: 170°}
