# What a Parallax servo did at one control step, published beside its twist.
#
# header.stamp: capture time of the features the step used (carried from the image header).
# header.frame_id: the frame of the twist (the sensor frame).
std_msgs/Header header

# parallax::Status of the step, as its number and its name (0 / "ok": the twist moves the arm).
uint8 status
string status_name

# True while the watchdog holds the arm (features older than its timeout, or none yet).
bool holding

# Age of the newest features at this step [s].
float64 feature_age

# Feature error: the largest |s - s*| over the tracked points [px].
float64 feature_error

# Points the step used, of those the servo tracks.
uint32 points_used
uint32 points_total
