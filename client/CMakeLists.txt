# client: targets are added here.
