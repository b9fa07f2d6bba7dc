# tests/components/rotor_state: filled in by its issue's work (see the issue tracker).
