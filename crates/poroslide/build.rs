//! No build step. The script exists so that the build-dependencies of Cargo.toml
//! (features of `syn`, for the proc macros built for the host) are part of every
//! build: one feature set of `syn`, so one build of serde_derive and of what uses it.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
}
