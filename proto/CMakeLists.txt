# proto: targets are added here.
