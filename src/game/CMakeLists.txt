# game module
