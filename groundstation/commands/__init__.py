"""One module per `gs` subcommand, each with `register(subparsers)`."""
