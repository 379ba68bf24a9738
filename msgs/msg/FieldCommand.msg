# Replace the applied field of a gelsim robot. Takes effect at the next simulation step;
# the field's time starts there.
std_msgs/Header header

# A single field (program empty) ...
FieldStep field
# ... or a program of timed steps (used when non-empty), optionally repeated.
FieldStep[] program
bool repeat
