//! ROS 2 adapter: message types (`gelsim_msgs` and the standard ones), their CDR form and
//! `ros2msg` schema text, conversions to and from the sim's observation and commands,
//! markers, the names and ids the node accepts, and the node.
pub mod cdr;
pub mod convert;
pub mod diagnostics;
pub mod markers;
pub mod messages;
pub mod names;
pub mod node;
pub mod schema;
