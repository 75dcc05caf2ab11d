control: A[ !Observer.Error U (Observer.OK && L_RobotBase_robot_base.goal && L_PTU_ptu.goal && L_Camera_camera.goal && L_Communication_communication.goal && L_OrbiterVisibility_visibility.goal) ]
