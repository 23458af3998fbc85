# server: targets are added here.
