//! Number formatting of every table and JSON file a study writes (the assess crate's,
//! so that a study and an assessment print a number the same way).

pub use rockfrag_assess::format::{json_num, num};
