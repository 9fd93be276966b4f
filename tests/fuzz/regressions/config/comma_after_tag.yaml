!tag ,
