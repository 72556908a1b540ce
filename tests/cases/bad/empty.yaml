# an empty case
