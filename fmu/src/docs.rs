//! `documentation/index.html` and the README's variable tables, generated from a model's
//! declaration. (Being written.)
