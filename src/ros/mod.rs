//! ROS 2 adapter: message types (`gelsim_msgs` and the standard ones), conversions to
//! and from the sim's observation and commands, markers, and the node.
pub mod convert;
pub mod markers;
pub mod messages;
pub mod node;
