# expect: the scene file is empty
