//! Batch squats: many prostheses and parameter studies, run in parallel or in shards, merged
//! into one cross-prosthesis comparison (thesis Figs. 4.16–4.23, Eq. 4.3).
#![warn(missing_docs)]
