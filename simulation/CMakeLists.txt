# simulation: see ../shared/design/ARCHITECTURE.md §3 for what belongs here.
