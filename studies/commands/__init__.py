"""One module per ``hmdv`` sub-command."""
