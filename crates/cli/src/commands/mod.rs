//! One module per command: arguments, the library calls, the output.

pub mod compare;
pub mod cycles;
pub mod fit;
pub mod frequency_response;
pub mod max_frequency;
pub mod optimize;
pub mod profile;
pub mod report;
pub mod simulate;
pub mod summary;
pub mod sweep;
pub mod validate;

/// Prints warnings on standard error, one per line.
pub fn warn(warnings: &[String]) {
    for w in warnings {
        eprintln!("etact: warning: {w}");
    }
}
