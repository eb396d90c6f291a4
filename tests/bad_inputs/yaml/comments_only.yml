# a formation file
# with nothing in it
