# One joint of a skeleton, world frame (metres).
float64[3] p
# Covariance, upper triangle: xx, xy, xz, yy, yz, zz (m^2).
float64[6] cov
float32 confidence
# An invalid joint's other fields mean nothing.
bool valid
