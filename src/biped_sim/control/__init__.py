"""The paper's controllers, their laws and stability, the gait, the robot's kinematics."""
