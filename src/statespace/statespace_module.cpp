// module statespace
