//! patchboard's tests: the examples of what it does.

mod support;
mod thesis;
