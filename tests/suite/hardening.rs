//! Bad input from every source (SPEC.md section 13, issue 10): each case names its source and the allowed range.
