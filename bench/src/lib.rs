//! Benchmarks of the project's FMUs (issue 7): see `docs/performance.md`.
