gravity:
  up:  5,000080,0,