//! Holds no code: the tests in `tests/` load the packaged FMU with the `fmi` crate and check
//! the exports against `fmi-sys` (see this crate's Cargo.toml for why they live apart).
