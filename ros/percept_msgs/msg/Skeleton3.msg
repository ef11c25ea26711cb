# percept's 18 joints, in its JointModel's order: nose, left_eye, right_eye, left_ear,
# right_ear, left_shoulder, right_shoulder, left_elbow, right_elbow, left_wrist, right_wrist,
# left_hip, right_hip, left_knee, right_knee, left_ankle, right_ankle, chest.
Joint3[<=32] joints
float32 score
int64 id
