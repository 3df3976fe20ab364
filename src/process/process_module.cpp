// module process
