"""One module per ``granflow`` subcommand (``add_arguments(parser)`` and ``main(args)``)."""
