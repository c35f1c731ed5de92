//! Probes the optional tools the tests run (`compiler/test-support/tools.rs`): each one found is
//! a cfg `have_NAME` that the tests needing it check.

#[path = "../test-support/tools.rs"]
mod tools;

fn main() {
    tools::emit();
}
