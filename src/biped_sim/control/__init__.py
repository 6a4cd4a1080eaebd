"""The controllers: the paper's laws, their stability, the gait, the robot's kinematics."""
