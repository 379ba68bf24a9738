pub mod convert;
pub mod messages;
