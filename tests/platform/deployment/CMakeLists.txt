# tests/platform/deployment: filled in by its issue's work (see the issue tracker).
