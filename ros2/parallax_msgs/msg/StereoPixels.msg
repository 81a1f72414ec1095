# The marker pixels of one stereo frame pair, as a Parallax vision node sends them to a servo
# node (the DDS form of the UDP stereo-features packet).
#
# header.stamp: capture time of the pair (the later of the left and right capture times).
# header.frame_id: the left camera's optical frame.
std_msgs/Header header

# Counts up by one per pair sent (wrapping); the receiver refuses duplicates and reordering.
uint32 frame_number

# Per point i (0 ≤ i < count): u_left, v_left, u_right, v_right [px], at 4*i … 4*i+3.
float64[] pixels

# Whether point i was found in the left and in the right image (length: the number of points).
bool[] left_valid
bool[] right_valid
