# IDL topics: filled in by the distributed-runtime issue.
