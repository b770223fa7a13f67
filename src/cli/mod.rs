//! The subcommands: each returns the exit status (0 ok, 1 a check failed or a regression,
//! 2 bad input — reported on stderr, nothing written).

pub mod compare;
pub mod exercise;
pub mod misc;
pub mod run;
pub mod solve;

/// Report an error and return exit status 2.
pub fn usage(msg: impl std::fmt::Display) -> u8 {
    eprintln!("error: {msg}");
    2
}
