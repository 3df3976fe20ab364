// module variance
