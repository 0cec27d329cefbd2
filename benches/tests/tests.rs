//! Integration tests of the benches crate, one binary with topic modules.

mod work_precision;
