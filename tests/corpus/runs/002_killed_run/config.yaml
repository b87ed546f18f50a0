# the resolved config would be here
