"""The pytest suite, in folders that mirror the code: plugin/ (pair_styles), decks/, post/
(postprocess), workflow/, validation/, bench/; shared helpers in tests.helpers (imported as
`from tests.helpers.lmprun import run_lmp`; pytest puts the repository root on sys.path
because tests/ is a package)."""
