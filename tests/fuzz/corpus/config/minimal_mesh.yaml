name: x
workspace: {min: [0,0,0], max: [1,1,1]}
robot: {start: [0.5,0.5,0.5], goal: [0.5,0.5,0.6], shape: {mesh: robot.off}}
