"""``python -m wrinkle.cli``: the ``wrinkle`` command."""

from wrinkle.cli import main

raise SystemExit(main())
