"""``aman`` subcommands, one module per area (see ``app.cli``)."""
