name: s
base: base.yaml
parameters: {robot.mass: &a [1, 2], robot.springs.stiffness: *a}
