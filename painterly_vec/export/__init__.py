"""A painting's outputs: the options for them, the painting or its pen plot as the outputs draw it,
the files, and conversions of what we wrote.
"""
