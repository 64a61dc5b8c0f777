# CLI integration tests.
