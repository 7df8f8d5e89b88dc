//! Problem files and output formats for lath.
