"""epuck_bringup: the whole robot as one command (`python -m epuck_bringup`), and its evaluation
(`python -m epuck_bringup.evaluate`)."""
