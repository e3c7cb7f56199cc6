# The eigen-analysis of a linear model at one flight condition.

std_msgs/Header header
LinearModel model          # the model the modes belong to (condition inside)
Mode[] modes               # one entry per real eigenvalue or complex pair, fastest last
