# Vehicle config for models/m100.xml. Mass, inertia, thrust limits (ctrlrange)
# and yaw-torque coefficients (gear) are read from the compiled MJCF.
model: m100.xml          # MJCF, relative to this file
body: m100               # the free body that is the vehicle
rotors: [m100_fl, m100_fr, m100_rr, m100_rl]   # its four thrust actuators
motor_tau_s: 0.03        # first-order rotor lag [s]; typical of 13 in propellers on M100 motors
