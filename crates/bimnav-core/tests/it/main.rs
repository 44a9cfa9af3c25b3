//! The one integration-test binary of bimnav-core: oracle and property tests.

mod field;
mod search;
