"""``python -m tropdem_post`` runs the CLI."""
from .cli import main

raise SystemExit(main())
