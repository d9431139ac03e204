//! rockfrag-learn: placeholder.
