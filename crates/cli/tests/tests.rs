//! Tests of the `etact` binary, one binary with a module per topic.

mod cli {
    pub mod commands;
    pub mod common;
    mod corners;
    mod cross_section;
    mod durable;
    mod fit;
    mod golden;
    mod laws;
    mod mechanics;
    mod report;
    mod robustness;
    mod sweep;
    mod u_shape;
}
