// module gmwm
